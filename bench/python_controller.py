#!/usr/bin/env python3
"""What a Python controller costs (docs/python.md "Speed", docs/benchmarks.md).

    PYTHONPATH=build/src/python /usr/bin/python3 bench/python_controller.py [--repeat 7]

The paper scenario (quarter car on Bullet, dt 1 ms, the law at 1 kHz, 4 s simulated:
4000 physics steps and 4000 control ticks), without a time series (csv=False), three
ways, interleaved (A B C A B C ...) so that the machine's load hits each alike:
  builtin   Simulation(sc) with the scenario's C++ law (the CLI's loop from Python)
  wrapped   a Python object whose update(m) calls the bound C++ law (the test's
            byte-for-byte controller): one Python call + one bound call per tick
  python    a Python callable computing a law in Python (a slip bang-bang), returning
            a float: what a user's controller costs
Reported per kind: wall time and CPU time of this process (time.process_time: the
time the run had the CPU, less sensitive to a loaded machine's preemption), the
minimum and the median of the repeats, the real-time factor (4 s / time), and the
cost of the Python call per tick: (time(python or wrapped) - time(builtin)) / 4000,
from the minima and from the medians. The load average is printed before and after.
"""
import argparse
import os
import statistics
import time
from pathlib import Path

import tractionlab as tl

ROOT = Path(__file__).resolve().parents[1]


def make(kind, sc):
    sim = tl.Simulation(sc, csv=False)
    if kind == "wrapped":
        inner = tl.builtin_controller(sc, 0)

        class Wrapped:
            def reset(self):
                inner.reset()

            def update(self, m):
                return inner.update(m)

        sim.set_controller(Wrapped(), wheel=0)
    elif kind == "python":
        t_max = sc.max_brake_torque

        def bang_bang(m):
            s = (m.v - m.wheel_speed) / max(m.v, m.wheel_speed, 0.01)
            return min(m.brake_demand, t_max) if s < 0.15 else 0.0

        sim.set_controller(bang_bang, wheel=0)
    return sim


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper" / "elhadri-braking.yaml"))
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    sc = tl.load(a.scenario)
    simulated = sc.duration
    ticks = int(round(sc.duration * sc.control_rate))
    kinds = ["builtin", "wrapped", "python"]
    times = {k: [] for k in kinds}
    cpu = {k: [] for k in kinds}
    load0 = os.getloadavg()
    for _ in range(a.repeat):
        for k in kinds:
            sim = make(k, sc)
            c0, t0 = time.process_time(), time.perf_counter()
            sim.run()
            times[k].append(time.perf_counter() - t0)
            cpu[k].append(time.process_time() - c0)
            assert abs(sim.t - simulated) < 1e-6 or sim.done
    load1 = os.getloadavg()
    print(f"scenario {sc.name}: {simulated} s simulated, {ticks} control ticks at {sc.control_rate:g} Hz, dt {sc.dt} s")
    print(f"load average before {load0[0]:.1f}, after {load1[0]:.1f}; {os.cpu_count()} CPUs; {a.repeat} runs each, interleaved")
    for label, d in [("wall", times), ("cpu", cpu)]:
        lo = {k: min(v) for k, v in d.items()}
        med = {k: statistics.median(v) for k, v in d.items()}
        for k in kinds:
            print(f"  {label:4s} {k:8s} min {lo[k] * 1e3:8.2f} ms ({simulated / lo[k]:6.0f}x real time)  "
                  f"median {med[k] * 1e3:8.2f} ms ({simulated / med[k]:6.0f}x)")
        for k in ["wrapped", "python"]:
            print(f"  {label:4s} {k}: {(lo[k] - lo['builtin']) / ticks * 1e6:.2f} us per control tick over the built-in "
                  f"law (minima), {(med[k] - med['builtin']) / ticks * 1e6:.2f} us (medians)")

if __name__ == "__main__":
    main()
