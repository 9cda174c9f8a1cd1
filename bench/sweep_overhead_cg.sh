#!/usr/bin/env bash
# Instructions a sweep executes per run beyond the physics (issue 15 item 4), a
# figure that the load of a shared machine does not move: callgrind counts every
# process of `tractionlab sweep` (the parent, the check and run workers) for N1
# and N2 runs of the paper campaign (-j1, --store sqlite), and the physics of the
# same runs alone (tl_sweep_overhead --physics-only: Simulation + run + studies);
# a run's share is the slope between N1 and N2 (start-up and the end cancel):
#   beyond the physics per run = slope(sweep, all processes) - slope(physics)
#   bash bench/sweep_overhead_cg.sh [BUILD_DIR=build] [N1=30] [N2=90]
# OLD=PATH/tractionlab: the same sweep slope for another binary (the physics of
# this build's bench binary; the physics code must be the same).
set -eu
B=${1:-build}
N1=${2:-30}
N2=${3:-90}
SRC=$(cd "$(dirname "$0")/.." && pwd)
W=$(mktemp -d)
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
VARY=('vehicle.mass=uniform(350,450)' 'road.mu=uniform(0.3,0.9)')
total() {  # the instructions of every callgrind file of a prefix
  local sum=0 f
  for f in "$1".*; do sum=$((sum + $(sed -n 's/^summary: \([0-9]*\).*/\1/p' "$f"))); done
  echo "$sum"
}
sweep_ir() {  # TL N
  rm -rf "$W/out" "$W"/sw.*
  valgrind --tool=callgrind --trace-children=yes --callgrind-out-file="$W/sw.%p" "$1" sweep "$PAPER" --out "$W/out" \
    --samples "$2" --seed 7 --vary "${VARY[0]}" --vary "${VARY[1]}" --store sqlite -j1 --quiet --no-plots >/dev/null 2>&1
  total "$W/sw"
}
physics_ir() {  # N
  rm -f "$W"/ph.*
  valgrind --tool=callgrind --callgrind-out-file="$W/ph.%p" "$B/bench/tl_sweep_overhead" "$PAPER" "$1" 7 "${VARY[@]}" --physics-only >/dev/null 2>&1
  total "$W/ph"
}
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
p1=$(physics_ir "$N1")
p2=$(physics_ir "$N2")
awk -v a="$p1" -v b="$p2" -v n1="$N1" -v n2="$N2" 'BEGIN { printf "physics alone: %d runs %.1f M, %d runs %.1f M: %.3f M instructions a run\n", n1, a / 1e6, n2, b / 1e6, (b - a) / (n2 - n1) / 1e6 }'
BINS=("$B/src/tractionlab")
[ -n "${OLD:-}" ] && BINS=("$OLD" "$B/src/tractionlab")
for TL in "${BINS[@]}"; do
  s1=$(sweep_ir "$TL" "$N1")
  s2=$(sweep_ir "$TL" "$N2")
  awk -v t="$TL" -v a="$s1" -v b="$s2" -v pa="$p1" -v pb="$p2" -v n1="$N1" -v n2="$N2" 'BEGIN {
    s = (b - a) / (n2 - n1); p = (pb - pa) / (n2 - n1)
    printf "%s\n  sweep, every process: %d runs %.1f M, %d runs %.1f M: %.3f M a run; beyond the physics %.3f M instructions a run\n", t, n1, a / 1e6, n2, b / 1e6, s / 1e6, (s - p) / 1e6
  }'
done
rm -rf "$W"
