"""tractionlab from Python: load a scenario, run it, step it with your own
controller, compare and sweep (docs/python.md).

    import tractionlab as tl
    sc = tl.load("scenarios/paper/elhadri-braking.yaml", overrides={"road.mu": 0.5})
    r = tl.run(sc)
    r.summary["stopping_distance_m"], r.series["w0_slip"]

Every function calls the library the CLI calls: the same loader (and messages),
the same simulation loop, the same output folders.
"""

import json
import os

from . import _core
from ._core import BuiltinController, Command, Measurement, Phase, PlantState, Valve, WheelState
from .errors import CommandError, ScenarioError

__all__ = [
    "load", "load_text", "run", "compare", "sweep", "Simulation", "RunResult", "Comparison", "SweepResult",
    "Scenario", "Measurement", "Command", "Phase", "Valve", "PlantState", "WheelState", "BuiltinController",
    "builtin_controller", "ScenarioError", "CommandError", "read_run",
]

Scenario = _core.Scenario

_STATUS = {0: "ok", 1: "expectation_failed", 3: "non_finite"}


def _yaml_value(v):
    """An override's value as YAML text: a str is YAML already (e.g. "[[0, 0.8], [2, 0.4]]",
    "none"); anything else is written as JSON (a YAML subset): numbers, bools, None,
    lists, dicts."""
    if isinstance(v, str):
        return v
    if hasattr(v, "tolist"):  # numpy scalars and arrays
        v = v.tolist()
    return json.dumps(v)


def _overrides(overrides):
    """{key.path: value}, [(key.path, value)], or ["key.path=value"] as [(path, yaml)]."""
    if not overrides:
        return []
    if isinstance(overrides, dict):
        items = overrides.items()
    else:
        items = []
        for o in overrides:
            if isinstance(o, str):
                if "=" not in o:
                    raise ScenarioError(f"--set {o}: expected key.path=value (for example --set road.mu=0.3)")
                k, v = o.split("=", 1)
                items.append((k, v))
            else:
                k, v = o
                items.append((k, v))
    return [(str(k), _yaml_value(v)) for k, v in items]


def load(path, overrides=None):
    """Load and validate a scenario file as `tractionlab check FILE --set ...` does.

    overrides: {"road.mu": 0.3, "controller.type": "none"} (a value: a number, bool,
    list, dict, or a str of YAML), applied in order like --set. Raises ScenarioError
    (the CLI's message, with .file, .line, .column, .message)."""
    return _core._load(os.fspath(path), _overrides(overrides))


def load_text(text, file="<text>", overrides=None):
    """The same from YAML text in memory (`file` names it in messages). compare and
    sweep need a scenario loaded from a file."""
    return _core._load_text(text, file, _overrides(overrides))


def builtin_controller(scenario, wheel=0):
    """The scenario's own law for one wheel (the C++ controller the CLI would build):
    .reset(), .update(measurement) -> Command (uses measurement.dt)."""
    return BuiltinController(scenario, wheel)


class RunResult:
    """One run: status ("ok", "expectation_failed", "non_finite"), exit_code (the CLI's:
    0, 1, 3), message (what became non-finite), summary (summary.json as a dict),
    series (the time series: numpy arrays by column name, docs/scenarios.md
    "Outputs"; empty without a time series). r["w0_slip"] is r.series["w0_slip"]."""

    def __init__(self, exit_code, message, summary, series):
        self.exit_code = exit_code
        self.status = _STATUS.get(exit_code, str(exit_code))
        self.message = message
        self.summary = summary
        self.series = series

    def __getitem__(self, column):
        return self.series[column]

    def __repr__(self):
        return f"<tractionlab.RunResult {self.status}, {len(self.series)} columns>"


def read_run(folder):
    """A run's folder written by the CLI (summary.json, timeseries.csv if any) as a RunResult."""
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    csv = os.path.join(folder, "timeseries.csv")
    series = {}
    if os.path.exists(csv):
        with open(csv, encoding="utf-8") as f:
            series = _core._parse_csv(f.read())
    code = {v: k for k, v in _STATUS.items()}.get(summary.get("status"), 5)
    return RunResult(code, "", summary, series)


class Simulation(_core.Simulation):
    """The CLI's loop (src/sim/simulation.cpp), stepped from Python.

    sim = Simulation(scenario)          # csv=False: no time series kept
    sim.set_controller(ctrl, wheel=0)   # a callable or an object with update(m) [and reset()]
    sim.step(); sim.run_until(2.0); sim.run()
    sim.state, sim.wheels, sim.measurement(0), sim.command(0), sim.demand
    sim.result()                        # RunResult: summary and series
    """

    def __init__(self, scenario, csv=True):
        super().__init__(scenario, csv)
        self.scenario = scenario
        self._csv = csv

    def summary(self):
        """summary.json of the run so far (as the CLI writes it at the end)."""
        return json.loads(self._result()[2])

    def series(self):
        """The time series so far: numpy arrays by column name."""
        return self._series() if self._csv else {}

    def result(self):
        code, message, text = self._result()
        return RunResult(code, message, json.loads(text), self.series())


def run(scenario, out=None, csv=True):
    """Run a scenario to its end, as `tractionlab run` does; a RunResult.

    out: also write the run's folder (out/timeseries.csv, out/summary.json) exactly
    as `tractionlab run FILE --out out` (--no-csv: csv=False)."""
    if out is not None:
        code, message, text = _core._run_dir(scenario, os.fspath(out), csv)
        r = read_run(os.fspath(out))
        r.exit_code, r.status, r.message = code, _STATUS.get(code, str(code)), message
        return r
    sim = Simulation(scenario, csv=csv)
    sim.run()
    return sim.result()


def _cli(command, scenario, args, sweep=False):
    if not scenario.from_file:
        raise ValueError(f"{command} runs the scenario's file: load it with tractionlab.load(path), not load_text")
    argv = ["tractionlab", command, scenario.file]
    for k, v in scenario.overrides:
        argv += ["--set", f"{k}={v}"]
    code, out, err = _core._run_cli(argv + args, sweep)
    if code == 2 and err and not err.startswith("tractionlab"):
        raise ScenarioError(err.strip())
    if code not in (0, 1, 3):
        raise CommandError(command, code, err)
    return code, out, err


class Comparison:
    """compare's folder: runs (label directory -> RunResult: "on", "off", or each
    controller's name), report (comparison.md's path), table (comparison.json as a
    dict), exit_code (the CLI's), out."""

    def __init__(self, out, code):
        self.out = out
        self.exit_code = code
        with open(os.path.join(out, "comparison.json"), encoding="utf-8") as f:
            self.table = json.load(f)
        self.report = os.path.join(out, "comparison.md")
        self.runs = {}
        for name in sorted(os.listdir(out)):
            if os.path.exists(os.path.join(out, name, "summary.json")):
                self.runs[name] = read_run(os.path.join(out, name))


def compare(scenario, out, controllers=None, plots=True):
    """`tractionlab compare FILE --out out` (the scenario's overrides as --set): the
    scenario against controller.type none ("on", "off"), or one run per name in
    controllers. Writes the CLI's folder; returns a Comparison."""
    args = ["--out", os.fspath(out), "--quiet"]
    if controllers:
        args += ["--controllers", ",".join(controllers)]
    if not plots:
        args.append("--no-plots")
    code, _, _ = _cli("compare", scenario, args)
    return Comparison(os.fspath(out), code)


class SweepResult:
    """sweep's folder: table (sweep.csv: column -> numpy array of floats where every
    value is a number, else a list of str), exit_code (0 every run has a summary, 1 a
    run failed without one), out, stdout (the CLI's report)."""

    def __init__(self, out, code, stdout):
        import csv as _csv
        import numpy as np

        self.out = out
        self.exit_code = code
        self.stdout = stdout
        self.table = {}
        path = os.path.join(out, "sweep.csv")
        if os.path.exists(path):
            with open(path, newline="", encoding="utf-8") as f:
                rows = list(_csv.reader(f))
            if rows:
                for k, name in enumerate(rows[0]):
                    col = [r[k] if k < len(r) else "" for r in rows[1:]]
                    try:
                        self.table[name] = np.array([float(x) if x != "" else np.nan for x in col])
                    except ValueError:
                        self.table[name] = col


def _axis(key, spec):
    if isinstance(spec, str):
        return f"{key}={spec}"
    if isinstance(spec, (list, tuple)) or hasattr(spec, "tolist"):
        vals = spec.tolist() if hasattr(spec, "tolist") else spec
        return f"{key}=" + ",".join(v if isinstance(v, str) else json.dumps(v) for v in vals)
    raise TypeError(f"sweep axis {key}: expected a str ('a:b:step', 'v1,v2', 'uniform(a,b)') or a list of values")


def sweep(scenario, out, grid=None, vary=None, samples=None, seed=None, compare=False, jobs=None, csv=False,
          metrics=None, plots=True, shard=None):
    """`tractionlab sweep FILE --out out ...` (README "Sweeps"): grid {key: "a:b:step" |
    [v1, v2, ...]}, vary {key: "uniform(a,b)" | "normal(m,s)" | "choice(v1,...)"} with
    samples and seed, compare (each run also with controller.type none), jobs
    (processes; default: the CPUs), csv (each run's time series), metrics (sweep.csv's
    plotted metrics), shard "I/N". Returns a SweepResult."""
    args = ["--out", os.fspath(out), "--quiet"]
    for k, v in (grid or {}).items():
        args += ["--grid", _axis(k, v)]
    for k, v in (vary or {}).items():
        args += ["--vary", f"{k}={v}"]
    if samples is not None:
        args += ["--samples", str(int(samples))]
    if seed is not None:
        args += ["--seed", str(int(seed))]
    if compare:
        args.append("--compare")
    if jobs is not None:
        args += ["-j", str(int(jobs))]
    if csv:
        args.append("--csv")
    for mname in metrics or []:
        args += ["--metric", mname]
    if not plots:
        args.append("--no-plots")
    if shard is not None:
        args += ["--shard", str(shard)]
    code, stdout, _ = _cli("sweep", scenario, args, sweep=True)
    return SweepResult(os.fspath(out), code, stdout)
