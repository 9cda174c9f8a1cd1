#!/usr/bin/env python3
"""What a sweep costs per run beyond the physics, measured so that a moving machine
cancels (issue 15 item 4; docs/campaigns.md).

Each round measures, one right after the other and in alternating order:
  physics: J processes side by side (tl_sweep_overhead --slice i/J --physics-only:
           Simulation + run + studies of the sweep's runs, no load, no output), as the
           sweep's J workers share the machine; its CPU per run;
  sweep:   `tractionlab sweep` of the same N runs, -jJ, --store sqlite: CPU of every
           process (user + sys, getrusage of the children) per run;
  start:   the same sweep of J runs (its start-up and end: parse, fork, database,
           sweep.csv, manifest), subtracted from the sweep's CPU before dividing by N.
  overhead per run = (CPU(sweep) - CPU(start)) / (N - J) - physics per run
and OLD=PATH adds the same sweep with another binary in each round. At the end: the
median, the lowest and the highest per-round overhead of each binary.

The sweep's CPU is also given as user and system time a run (beyond the start), and,
for a binary whose workers write TL_SWEEP_CPU_LOG (since 21 Dec 2026, store5), the
overhead against the physics timed inside its own run workers ("in situ": the same
binary, processes and minute; the bench binary's physics is compiled apart, and its
LTO inlines the physics differently, docs/campaigns.md):
  in situ overhead per run = (CPU(sweep) - physics in its workers) beyond the start / (N - J)

  python3 bench/sweep_overhead_paired.py [BUILD_DIR=build] [RUNS=1000] [JOBS=2] [ROUNDS=9]
  OLD=/path/to/old/tractionlab python3 bench/sweep_overhead_paired.py build 1000 2 9
"""
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile

B = sys.argv[1] if len(sys.argv) > 1 else "build"
N = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
J = int(sys.argv[3]) if len(sys.argv) > 3 else 2
ROUNDS = int(sys.argv[4]) if len(sys.argv) > 4 else 9
SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER = os.path.join(SRC, "scenarios/paper/elhadri-braking.yaml")
VARY = ["vehicle.mass=uniform(350,450)", "road.mu=uniform(0.3,0.9)"]
BENCH = os.path.join(B, "bench/tl_sweep_overhead")
BINS = [("new", os.path.join(B, "src/tractionlab"))]
if os.environ.get("OLD"):
    BINS.insert(0, ("old", os.environ["OLD"]))
TMP = tempfile.mkdtemp(prefix="tl-overhead-")


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def children_us():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime, r.ru_stime


def load():
    with open("/proc/loadavg") as f:
        return f.read().split()[0]


def physics_ms():
    """Physics CPU per run (ms) of J processes side by side, each its slice of the N runs."""
    procs = [subprocess.Popen([BENCH, PAPER, str(N), "7", *VARY, "--slice", f"{i}/{J}", "--physics-only"],
                              stdout=subprocess.PIPE, text=True) for i in range(J)]
    outs = [p.communicate()[0] for p in procs]
    if any(p.returncode for p in procs):
        sys.exit(f"tl_sweep_overhead failed: {outs}")
    runs = [int(o.split()[1]) for o in outs]
    ms = [float(o.split("physics")[1].split()[0]) for o in outs]
    return sum(r * m for r, m in zip(runs, ms)) / sum(runs)


def sweep_cpu(tl, samples):
    """(user s, sys s, physics s timed in its run workers or None) of one sweep."""
    out = os.path.join(TMP, "sweep")
    log = os.path.join(TMP, "cpu.log")
    shutil.rmtree(out, ignore_errors=True)
    if os.path.exists(log):
        os.remove(log)
    u0, s0 = children_us()
    subprocess.run([tl, "sweep", PAPER, "--out", out, "--samples", str(samples), "--seed", "7", "--vary", VARY[0],
                    "--vary", VARY[1], "--store", "sqlite", f"-j{J}", "--quiet", "--no-plots"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, TL_SWEEP_CPU_LOG=log))
    u1, s1 = children_us()
    physics = None
    if os.path.exists(log):
        with open(log) as f:
            physics = sum(float(l.split()[l.split().index("physics_s") + 1]) for l in f if "physics_s" in l)
    return u1 - u0, s1 - s0, physics


def main():
    print(f"machine: {os.cpu_count()} cores, load {load()}; {N} runs of the paper campaign, -j{J}, {ROUNDS} rounds")
    over = {name: [] for name, _ in BINS}
    insitu = {name: [] for name, _ in BINS}
    user = {name: [] for name, _ in BINS}
    system = {name: [] for name, _ in BINS}
    for rnd in range(ROUNDS):
        steps = ["physics"] + [name for name, _ in BINS]
        if rnd % 2:
            steps.reverse()  # alternate the order: a drift of the machine cancels over rounds
        got, line = {}, []
        for s in steps:
            if s == "physics":
                got[s] = physics_ms()
            else:
                tl = dict(BINS)[s]
                su, ss, sp = sweep_cpu(tl, J)
                tu, ts, tp = sweep_cpu(tl, N)
                k = 1e3 / (N - J)
                situ = None if sp is None or tp is None else k * ((tu + ts - tp) - (su + ss - sp))
                got[s] = (1e3 * (tu + ts) / N, k * (tu + ts - su - ss), k * (tu - su), k * (ts - ss), situ,
                          None if tp is None else 1e3 * tp / N)
        p = got["physics"]
        line.append(f"round {rnd + 1} (load {load()}): physics {p:.3f} ms/run")
        for name, _ in BINS:
            per_run, beyond_start, u, sy, situ, wphys = got[name]
            over[name].append(beyond_start - p)
            user[name].append(u)
            system[name].append(sy)
            txt = (f"{name}: {per_run:.3f} ms/run, beyond the start {beyond_start:.3f} (user {u:.3f}, sys {sy:.3f}) "
                   f"-> overhead {beyond_start - p:.3f} ms")
            if situ is not None:
                insitu[name].append(situ)
                txt += f", in situ {situ:.3f} ms (its workers' physics {wphys:.3f} ms/run)"
            line.append(txt)
        print("; ".join(line), flush=True)
    for name, _ in BINS:
        o = over[name]
        print(f"{name}: overhead a run beyond the physics: median {statistics.median(o):.3f} ms, "
              f"lowest {min(o):.3f}, highest {max(o):.3f} ({len(o)} rounds); "
              f"user a run median {statistics.median(user[name]):.3f} ms, sys {statistics.median(system[name]):.3f} ms")
        if insitu[name]:
            i = insitu[name]
            print(f"{name}: in situ (against its own workers' physics): median {statistics.median(i):.3f} ms, "
                  f"lowest {min(i):.3f}, highest {max(i):.3f}")
    print(f"load at the end {load()}")
    shutil.rmtree(TMP, ignore_errors=True)


if __name__ == "__main__":
    main()
