#!/usr/bin/env bash
# The measured model of a campaign (docs/campaigns.md): Monte Carlo sweeps of the
# paper scenario (mass and mu sampled) of 1e3, 1e4 and 1e5 runs with the SQLite
# store: wall and CPU time, runs/s, peak memory, bytes a run in the store; then
# the merge of each (sweep.csv, and with the figures), and of 4 shards.
#   bash bench/campaign_model.sh [BUILD_DIR=build] [JOBS=2] [SIZES="1000 10000 100000"]
set -eu
B=${1:-build}
J=${2:-2}
SIZES=${3:-1000 10000 100000}
TL="$B/src/tractionlab"
SRC=$(cd "$(dirname "$0")/.." && pwd)
OUT=${OUT:-$(mktemp -d)}
mkdir -p "$OUT"
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
MC=(--vary 'vehicle.mass=uniform(350,450)' --vary 'road.mu=uniform(0.3,0.9)' --seed 7 --store sqlite --no-plots --quiet)
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%H:%M)"
for n in $SIZES; do
  d="$OUT/mc$n"
  rm -rf "$d"
  /usr/bin/time -f "%e %U %S %M" -o "$OUT/t" "$TL" sweep "$PAPER" --out "$d" --samples "$n" "${MC[@]}" -j"$J" >/dev/null 2>"$OUT/err" ||
    { echo "sweep $n failed: $(tail -3 "$OUT/err")"; continue; }
  read -r w u s m <"$OUT/t"
  db=$(stat -c %s "$d/store/shard-0-of-1.sqlite")
  csv=$(stat -c %s "$d/sweep.csv")
  /usr/bin/time -f "%e %M" -o "$OUT/tm" "$TL" merge "$d" --out "$OUT/merged$n" --no-plots --quiet
  read -r mw mm <"$OUT/tm"
  /usr/bin/time -f "%e %M" -o "$OUT/tp" "$TL" merge "$d" --out "$OUT/plots$n" --quiet >/dev/null
  read -r pw pm <"$OUT/tp"
  cmp -s "$d/sweep.csv" "$OUT/merged$n/sweep.csv" || echo "  merged sweep.csv differs from the sweep's own"
  awk -v n="$n" -v j="$J" -v w="$w" -v u="$u" -v s="$s" -v m="$m" -v db="$db" -v csv="$csv" -v mw="$mw" -v mm="$mm" -v pw="$pw" -v pm="$pm" 'BEGIN {
    printf "%7d runs -j%d: wall %7.1f s, %6.1f runs/s; CPU %7.1f s = %.3f ms/run; peak RSS %5.1f MB; store %6.1f MB = %4.0f B/run; sweep.csv %5.1f MB; merge %5.2f s (%4.1f MB), with figures %5.2f s (%4.1f MB)\n",
      n, j, w, n / w, u + s, 1e3 * (u + s) / n, m / 1024, db / 1e6, db / n, csv / 1e6, mw, mm / 1024, pw, pm / 1024 }'
done
# Four shards of the 1e4 sweep (one after another), merged.
n=10000
for k in 0 1 2 3; do "$TL" sweep "$PAPER" --out "$OUT/sh$k" --samples $n "${MC[@]}" --shard $k/4 -j"$J" >/dev/null 2>&1; done
/usr/bin/time -f "%e %M" -o "$OUT/t4" "$TL" merge "$OUT"/sh0 "$OUT"/sh1 "$OUT"/sh2 "$OUT"/sh3 --out "$OUT/m4" --no-plots --quiet
read -r w4 m4 <"$OUT/t4"
cmp -s "$OUT/m4/sweep.csv" "$OUT/mc$n/sweep.csv" && same=identical || same=DIFFERENT
echo "  4 shards of $n runs merged: $w4 s, $(awk -v m="$m4" 'BEGIN{printf "%.1f", m/1024}') MB; sweep.csv $same to the single-process one"
echo "done $(date -u +%H:%M), load $(cut -d' ' -f1-3 /proc/loadavg)"
