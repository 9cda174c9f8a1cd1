#!/usr/bin/env bash
# An output folder is one run's files, written as a set (README "Files appear only
# when complete", src/include/tractionlab/run/output_folder.hpp): the reproductions
# of issue 10 item 9 (torn and stale folders) and item 10 (unbounded outputs).
#  - a second writer of a locked folder is refused (exit 4) and writes nothing;
#  - `run A --out d` then `run B --out d --no-csv` leaves no time series of A;
#  - a run killed in a folder of an earlier complete run leaves no summary.json;
#  - a compare into a folder of an earlier compare leaves none of its plots;
#  - a sweep redoes a run whose summary.json is 0 bytes, torn, or another run's;
#  - a run whose summary cannot be written leaves no time series either;
#  - a run whose outputs cannot fit is refused before it starts (exit 2, the estimate
#    and the free space), and absurd --samples are refused, not a crash.
# Usage: output_folders.sh TRACTIONLAB SOURCE_DIR WORK_DIR
set -u
TL=$1
SRC=$2
W=$3
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
SHORT=(--set sim.duration=0.5 --set "expect={}")
rm -rf "$W"
mkdir -p "$W"
cd "$W" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
expect() {  # expect NAME CODE PATTERN ARGS...
  local name=$1 code=$2 pattern=$3
  shift 3
  "$TL" "$@" >"$W/$name.log" 2>&1
  local rc=$?
  [ $rc -eq "$code" ] || fail "$name: exit $rc, expected $code ($(head -c 600 "$W/$name.log"))"
  [ -z "$pattern" ] || grep -qE -- "$pattern" "$W/$name.log" || fail "$name: output does not match '$pattern': $(head -c 600 "$W/$name.log")"
}

# 1. Two writers: the folder is locked while a run writes it (flock(1) holds the
#    same lock a run takes); the second is refused and touches nothing.
"$TL" run "$PAPER" "${SHORT[@]}" --out two --quiet || fail "two: first run exit $?"
before=$(cat two/summary.json)
if command -v flock >/dev/null 2>&1; then
  flock two sleep 3 &
  holder=$!
  sleep 0.5
  expect locked 4 "two: another tractionlab is writing this folder" run "$PAPER" "${SHORT[@]}" --set road.mu=0.3 --out two --quiet
  [ "$(cat two/summary.json)" = "$before" ] || fail "locked: the refused run changed summary.json"
  wait $holder
else
  echo "note: flock(1) not installed, the locked-folder case is not checked"
fi
# Two real runs at once into one folder: one wins, the other is refused (or runs
# after it); either way the folder is one run's: rows of one time series.
"$TL" run "$PAPER" --set sim.duration=3 --set "expect={}" --out race --quiet >race1.log 2>&1 &
p1=$!
"$TL" run "$PAPER" --set sim.duration=3 --set "expect={}" --set road.mu=0.3 --out race --quiet >race2.log 2>&1
rc2=$?
wait $p1
rc1=$?
{ [ $rc1 -eq 0 ] || [ $rc1 -eq 4 ]; } && { [ $rc2 -eq 0 ] || [ $rc2 -eq 4 ]; } || fail "race: exits $rc1 $rc2"
[ "$(grep -c '^t,' race/timeseries.csv)" = 1 ] || fail "race: more than one header in timeseries.csv"
awk -F, 'NR > 2 && $1 + 0 <= prev + 0 { bad = 1 } { prev = $1 } END { exit bad }' race/timeseries.csv ||
  fail "race: the time column of timeseries.csv is not increasing (two runs' rows mixed)"

# 2. A stale time series: run A with CSV, then B without into the same folder.
"$TL" run "$PAPER" "${SHORT[@]}" --out stale --quiet || fail "stale: A exit $?"
"$TL" run "$PAPER" "${SHORT[@]}" --set road.mu=0.3 --out stale --no-csv --quiet || fail "stale: B exit $?"
[ ! -e stale/timeseries.csv ] || fail "stale: A's timeseries.csv is left beside B's summary.json"
grep -q '"status": "ok"' stale/summary.json || fail "stale: no summary of B"

# 3. A run killed in a folder holding an earlier complete run.
"$TL" run "$PAPER" "${SHORT[@]}" --out killed --quiet || fail "killed: A exit $?"
"$TL" run "$PAPER" --set sim.duration=300 --set driver.brake_torque=0 --set "expect={}" --out killed --quiet >/dev/null 2>&1 &
pk=$!
for _ in $(seq 50); do [ -e killed/timeseries.csv.part ] && break; sleep 0.1; done
kill -9 $pk
wait $pk 2>/dev/null
[ ! -e killed/summary.json ] || fail "killed: the earlier run's summary.json is left beside the killed run's files"
[ ! -e killed/timeseries.csv ] || fail "killed: the earlier run's timeseries.csv is left"
"$TL" run "$PAPER" "${SHORT[@]}" --out killed --quiet || fail "killed: rerun exit $?"
[ ! -e killed/timeseries.csv.part ] || fail "killed: the killed run's .part is left after a rerun"

# 4. A comparison's folder: a rerun without figures leaves none of the earlier ones.
mkdir -p cmp/plots && echo old >cmp/plots/speeds.png && echo '{}' >cmp/comparison.json
"$TL" compare "$PAPER" "${SHORT[@]}" --out cmp --quiet --no-plots || fail "cmp: exit $?"
[ ! -e cmp/plots ] || fail "cmp: an earlier comparison's plots/ is left"
grep -q '"runs"\|"on"' cmp/comparison.json || fail "cmp: comparison.json not rewritten"

# 4b. Frames: a shorter run into the frames folder of a longer one leaves none of its frames.
if "$TL" run "$PAPER" --set sim.duration=0.2 --set "expect={}" --set "render={fps: 10, width: 64, height: 48}" --no-csv \
     --frames fr --out frrun --quiet >fr.log 2>&1; then
  "$TL" run "$PAPER" --set sim.duration=0.1 --set "expect={}" --set "render={fps: 10, width: 64, height: 48}" --no-csv \
    --frames fr --out frrun --quiet >fr.log 2>&1 || fail "frames: second run exit $? ($(cat fr.log))"
  [ "$(ls fr | grep -c '^frame_.*\.png$')" = 2 ] || fail "frames: $(ls fr | tr '\n' ' ') (expected the 2 frames of the second run)"
else
  echo "note: no frames here ($(head -c 200 fr.log)): the frames folder case is not checked"
fi

# 5. A sweep: a 0-byte, a torn and another run's summary.json are not done.
"$TL" sweep "$PAPER" "${SHORT[@]}" --grid road.mu=0.4,0.6,0.8 --out sw --quiet --no-plots -j1 || fail "sw: exit $?"
grep -q '"run": "p0001"' sw/runs/p0001/summary.json || fail "sw: summary.json does not name its run"
: >sw/runs/p0000/summary.json
head -c 100 sw/runs/p0001/summary.json >sw/runs/p0001/summary.json.t && mv sw/runs/p0001/summary.json.t sw/runs/p0001/summary.json
sed 's/"run": "p0002"/"run": "p0000"/' sw/runs/p0002/summary.json >x && mv x sw/runs/p0002/summary.json
"$TL" sweep "$PAPER" "${SHORT[@]}" --grid road.mu=0.4,0.6,0.8 --out sw --no-plots -j1 >sw.log 2>&1 || fail "sw: resume exit $? ($(cat sw.log))"
grep -q "3 run, 0 already complete" sw.log || fail "sw: $(grep '^sweep:' sw.log)"
for id in p0000 p0001 p0002; do
  grep -q "\"run\": \"$id\"" sw/runs/$id/summary.json || fail "sw: $id not redone"
done
[ "$(grep -c ',ok,' sw/sweep.csv)" = 3 ] || fail "sw: sweep.csv $(cat sw/sweep.csv)"
# merge: a summary copied from another run's folder is not this run's result.
cp sw/runs/p0000/summary.json sw/runs/p0001/summary.json
"$TL" merge sw --out swm --no-plots --quiet >/dev/null 2>&1
grep -q '^p0001,0,0.6,error,.*the summary of run p0000, not of p0001' swm/sweep.csv || fail "merge: $(grep '^p0001' swm/sweep.csv)"

# 6. A summary that cannot be written (the file-size limit set between the two files
#    is not possible from outside, so: a folder planted at summary.json, which the
#    rename cannot replace): exit 4, and the committed time series is taken back.
mkdir -p nosum/summary.json/x
expect nosum 4 "cannot rename" run "$PAPER" "${SHORT[@]}" --out nosum --quiet
[ ! -e nosum/timeseries.csv ] || fail "nosum: a complete timeseries.csv is left without its summary"
ls nosum/*.part >/dev/null 2>&1 && fail "nosum: a .part is left: $(ls nosum)"

# 7. Outputs that cannot fit: refused before anything is written (exit 2).
expect huge-csv 2 "time series \(1000000002 rows x 19 columns\) may write up to about [0-9.]+ GB into huge, which has .* free" \
  run "$PAPER" --set sim.duration=1e6 --set sim.stop_speed=0 --out huge
[ ! -e huge ] || fail "huge-csv: the refused run made its folder"
expect huge-nocsv-ok 0 "" check "$PAPER" --set sim.duration=1e6
expect huge-frames 2 "the frames \(.* PNG frames of 1280x720\) may write up to about .* free" \
  run "$PAPER" --set sim.duration=1e5 --set "render={fps: 1000}" --no-csv --out hugeframes
[ ! -e hugeframes ] || fail "huge-frames: the refused run made its folder"
expect huge-video 2 "the video \(.* frames of 1280x720\) may write up to about .* free" \
  run "$PAPER" --set sim.duration=1e5 --set "render={fps: 1000}" --no-csv --out hugevideo --video hugevideo.mp4
[ ! -e hugevideo ] && [ ! -e hugevideo.mp4 ] || fail "huge-video: the refused run made its folder or its video"
expect huge-sweep 2 "runs of this shard may write up to about .* free; leave out --csv" \
  sweep "$PAPER" --set sim.duration=1e5 --set sim.stop_speed=0 --grid road.mu=0.1:1:0.1 --csv --out hugesweep
[ ! -e hugesweep ] || fail "huge-sweep: the refused sweep made its folder"

# 8. Absurd --samples: a clear refusal, never an abort; huge dry runs stream.
V=(--vary "vehicle.mass=uniform(350,450)")
expect samples-max 2 "^tractionlab sweep: --samples 9223372036854775807: the sweep has more than 1e12 runs \(expected at most 1e9 runs" \
  sweep "$PAPER" --samples 9223372036854775807 "${V[@]}" --dry-run
expect samples-1e11 2 "^tractionlab sweep: --samples 100000000000: the sweep has 100000000000 runs \(expected at most 1e9" \
  sweep "$PAPER" --samples 100000000000 "${V[@]}" --dry-run
expect samples-grid 2 "x 2 arms" sweep "$PAPER" --samples 600000000 "${V[@]}" --compare --dry-run
expect samples-run 2 "the folders store lists every run in manifest.json and writes a folder a run, so it runs at most 1e7 .use --store sqlite" \
  sweep "$PAPER" --samples 20000000 "${V[@]}" --out big-mc
[ ! -e big-mc ] || fail "samples-run: the refused sweep made its folder"
# 1e8 samples as a dry run: the first lines come at once, in bounded memory.
# (ulimit -v only where AddressSanitizer does not run: its shadow memory needs terabytes of address space.)
( [ -n "${ASAN_OPTIONS:-}" ] || ulimit -v 400000; timeout 10 "$TL" sweep "$PAPER" --samples 100000000 "${V[@]}" --dry-run --shard 0/1000000 | head -3 >mc-head.txt )
[ "$(head -1 mc-head.txt)" = "100000000 runs; shard 0/1000000 has 100" ] || fail "samples 1e8 dry run: $(cat mc-head.txt)"
grep -q '^s00000000  seed ' mc-head.txt || fail "samples 1e8 dry run ids: $(cat mc-head.txt)"

if [ $fails -ne 0 ]; then
  echo "$fails failures" >&2
  exit 1
fi
echo "cli output folders: ok"
