"""tractionlab.run: the CLI's run (summary.json, timeseries.csv), as a dict and numpy arrays."""
import json

import numpy as np

import tractionlab as tl


def cli_series(folder):
    """timeseries.csv read with Python's own float(): not the bindings' parser."""
    lines = (folder / "timeseries.csv").read_text().splitlines()
    names = lines[0].split(",")
    rows = [[float(x) for x in l.split(",")] for l in lines[1:]]
    return {n: np.array([r[k] for r in rows]) for k, n in enumerate(names)}


def test_run_is_the_cli_run(paper, paper_cli_run):
    r = tl.run(tl.load(paper))
    assert r.status == "ok" and r.exit_code == 0
    assert r.summary == json.loads((paper_cli_run / "summary.json").read_text())
    ref = cli_series(paper_cli_run)
    assert list(r.series) == list(ref)
    for name, col in ref.items():
        assert r.series[name].dtype == np.float64
        assert np.array_equal(r.series[name], col), name  # bit for bit: the CSV is round-trip exact
    assert r["w0_slip"] is r.series["w0_slip"]


def test_run_into_a_folder_writes_the_cli_folder(paper, paper_cli_run, tmp_path):
    r = tl.run(tl.load(paper), out=tmp_path / "run")
    for f in ["timeseries.csv", "summary.json"]:
        assert (tmp_path / "run" / f).read_bytes() == (paper_cli_run / f).read_bytes(), f
    assert r.exit_code == 0 and r.summary["status"] == "ok"


def test_series_is_physically_consistent(paper):
    """The position is the integral of the speed (trapezoid, dt = 1 ms), and the paper's
    law holds 15 % slip through the active window: independent of the bindings' parsing."""
    r = tl.run(tl.load(paper))
    t, x, v = r["t"], r["x"], r["v"]
    assert np.all(np.diff(t) > 0)
    x_int = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    assert abs(x_int[-1] - (x[-1] - x[0])) < 0.02 * (x[-1] - x[0])
    active = (t > 1.6) & (t < 3.5)
    assert abs(np.median(r["w0_slip"][active]) - 0.15) < 0.03


def test_expectation_failure_is_a_status_not_an_exception(paper):
    r = tl.run(tl.load(paper, {"controller.type": "none"}), csv=False)
    # ABS off: the wheel locks, the lock bound of the paper scenario fails (exit 1).
    assert r.exit_code == 1 and r.status == "expectation_failed" and r.series == {}
    assert r.summary["status"] == "expectation_failed"
