#!/usr/bin/env bash
# Instructions a sweep executes per run beyond the physics (issue 15 item 4), a
# figure that the load of a shared machine does not move: callgrind counts every
# process of `tractionlab sweep` (the parent, the check and run workers) for N1
# and N2 runs of the paper campaign (-j1, --store sqlite); the physics is what the
# run workers spend in `run_one` outside the run's load (Simulation, run, studies,
# the result's encoding); a run's share is the slope between N1 and N2 (start-up
# and the end cancel):
#   beyond the physics per run = slope(every process) - slope(run_one - its load)
#   bash bench/sweep_overhead_cg.sh [BUILD_DIR=build] [N1=10] [N2=40]
# OLD=PATH/tractionlab: the same for another binary, in the same call.
set -eu
B=${1:-build}
N1=${2:-10}
N2=${3:-40}
SRC=$(cd "$(dirname "$0")/.." && pwd)
W=$(mktemp -d)
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
VARY=('vehicle.mass=uniform(350,450)' 'road.mu=uniform(0.3,0.9)')
# "TOTAL PHYSICS" of the callgrind files of one sweep: every process's instructions;
# in the files with run_one: its inclusive count minus the largest inclusive count
# of the run's load under it (load_run, ParsedScenario::load or ::Impl::load: nested).
count() {
  local total=0 physics=0 f
  for f in "$W"/sw.*; do
    total=$((total + $(sed -n 's/^summary: \([0-9]*\).*/\1/p' "$f")))
    physics=$((physics + $(callgrind_annotate --inclusive=yes --threshold=100 "$f" 2>/dev/null | tr -d ',' | awk '
      /::run_one\(/ { if ($1 > r) r = $1 }
      /load_run\(|ParsedScenario::load\(|ParsedScenario::Impl::load\(/ { if ($1 > l) l = $1 }
      END { print (r > 0 ? r - l : 0) }')))
  done
  echo "$total $physics"
}
sweep_ir() {  # TL N
  rm -rf "$W/out" "$W"/sw.*
  valgrind --tool=callgrind --trace-children=yes --callgrind-out-file="$W/sw.%p" "$1" sweep "$PAPER" --out "$W/out" \
    --samples "$2" --seed 7 --vary "${VARY[0]}" --vary "${VARY[1]}" --store sqlite -j1 --quiet --no-plots >/dev/null 2>&1
  count
}
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
BINS=("$B/src/tractionlab")
[ -n "${OLD:-}" ] && BINS=("$OLD" "$B/src/tractionlab")
for TL in "${BINS[@]}"; do
  read -r t1 p1 < <(sweep_ir "$TL" "$N1")
  read -r t2 p2 < <(sweep_ir "$TL" "$N2")
  awk -v t="$TL" -v a="$t1" -v b="$t2" -v pa="$p1" -v pb="$p2" -v n1="$N1" -v n2="$N2" 'BEGIN {
    s = (b - a) / (n2 - n1); p = (pb - pa) / (n2 - n1)
    printf "%s\n  every process: %d runs %.1f M, %d runs %.1f M: %.3f M a run; physics %.3f M a run; beyond the physics %.3f M instructions a run\n", t, n1, a / 1e6, n2, b / 1e6, s / 1e6, p / 1e6, (s - p) / 1e6
  }'
done
rm -rf "$W"
