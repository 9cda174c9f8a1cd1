#!/usr/bin/env bash
# Sweep scaling: the same 24-run sweep (each run DURATION s simulated) with -j1 and -j2;
# prints the wall times and the speed-up. Best of REPEATS. The runs cruise at
# 24 m/s (the drive torque 84.2 N m balances the resistances there).
#   bash bench/sweep_scaling.sh [BUILD_DIR=build] [REPEATS=3] [JOBS=2] [DURATION=100]
set -eu
B=${1:-build}
N=${2:-3}
J=${3:-2}
D=${4:-100}
TL="$B/src/tractionlab"
SRC=$(cd "$(dirname "$0")/.." && pwd)
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
ARGS=(sweep "$SRC/scenarios/paper/elhadri-braking.yaml" --grid road.mu=0.3:1.0:0.1 --grid controller.model_error=0,0.25,0.5
      --set sim.duration=$D --set driver.brake_torque=0 --set driver.drive_torque=84.2 --set "expect={}" --no-plots --quiet)
best() {
  local bw=1e9
  for _ in $(seq "$N"); do
    rm -rf "$OUT/s"
    t0=$(date +%s%N)
    "$TL" "${ARGS[@]}" --out "$OUT/s" "$@" >/dev/null 2>&1
    t1=$(date +%s%N)
    w=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.4f", (b - a) / 1e9}')
    if awk "BEGIN{exit !($w < $bw)}"; then bw=$w; fi
  done
  echo "$bw"
}
w1=$(best -j1)
wj=$(best -j"$J")
awk -v a="$w1" -v b="$wj" -v j="$J" -v d="$D" 'BEGIN{printf "24 runs x %s s: -j1 %.3f s, -j%d %.3f s, speed-up %.2fx\n", d, a, j, b, a / b}'
