#!/usr/bin/env bash
# The sweep contract end to end: bad input stops before anything runs (exit 2,
# nothing written); a single-process sweep equals, byte for byte, the same sweep
# run as shards through GNU parallel and merged (separate folders, one shared
# folder, and Slurm array variables); an interrupted sweep resumes without
# redoing complete runs; a run that fails is recorded and the others go on.
# Usage: sweep_e2e.sh TRACTIONLAB SOURCE_DIR WORK_DIR
. "$(dirname "${BASH_SOURCE[0]}")/e2e_setup.sh" "$@"  # TL SRC W PAPER, fail()

# 8 short runs: 2 x 2 grid, ABS on and off.
AXES=(--grid road.mu=0.4,0.8 --grid controller.model_error=0,0.5 --compare --set sim.duration=1.5 --no-plots)

expect_bad() {  # name pattern args...
  local name=$1 pattern=$2
  shift 2
  "$TL" sweep "$PAPER" --out "$W/bad-$name" "$@" >"$W/bad-$name.log" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2 ($(cat "$W/bad-$name.log"))"
  grep -q -- "$pattern" "$W/bad-$name.log" || fail "$name: message does not match '$pattern': $(cat "$W/bad-$name.log")"
  [ ! -e "$W/bad-$name" ] || fail "$name: bad input must write nothing, but $W/bad-$name exists"
}
expect_bad unknown-key "sweep run p0000: --set road.muu=0.4: unknown key 'muu' in 'road'" --grid road.muu=0.4,0.8
expect_bad bad-value "sweep run p0001: --set road.mu=0: 'road.mu' must be > 0" --grid road.mu=0.4:0:-0.4
expect_bad empty-range "--grid road.mu=1:0.2:0.1: empty range" --grid road.mu=1:0.2:0.1
expect_bad zero-samples "--samples 0: zero samples" --samples 0 --vary "vehicle.mass=uniform(350,450)"
expect_bad bad-dist "--vary vehicle.mass=uniform(350): malformed distribution" --samples 4 --vary "vehicle.mass=uniform(350)"
expect_bad no-samples "needs --samples" --vary "vehicle.mass=uniform(350,450)"
expect_bad bad-shard "--shard 3/3: expected 0 <= I < N" --grid road.mu=0.4,0.8 --shard 3/3
expect_bad bad-set "--set sim.duraton=1: unknown key 'duraton'" --grid road.mu=0.4,0.8 --set sim.duraton=1

# A bad value in a later run with the sqlite store, whose check does not load a run
# that changes only numbers of keys one check decides (ParsedScenario::known_valid):
# exactly the message of the load (the whole line, as the binary before that check
# wrote it), exit 2, nothing written. A number out of range, beyond 1e9, not a number,
# a choice, another shape, and rules across sections (wheel mass, control period).
expect_line() {  # name line args...
  local name=$1 line=$2
  shift 2
  "$TL" sweep "$PAPER" --out "$W/bad-$name" --store sqlite --quiet --no-plots "$@" >"$W/bad-$name.log" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2 ($(cat "$W/bad-$name.log"))"
  [ "$(cat "$W/bad-$name.log")" = "tractionlab sweep: $line" ] || fail "$name: message $(cat "$W/bad-$name.log"), expected: $line"
  [ ! -e "$W/bad-$name" ] || fail "$name: bad input must write nothing, but $W/bad-$name exists"
}
expect_line sq-range "sweep run p0002: --set road.mu=0: 'road.mu' must be > 0, got 0" --grid road.mu=0.8,0.4,0
expect_line sq-large "sweep run p0002: --set vehicle.mass=2e9: 'vehicle.mass' must lie in [-1e9, 1e9] (no physical value of a scenario is larger), got 2e9" \
  --grid vehicle.mass=400,380,2e9
expect_line sq-not-number "sweep run p0002: --set vehicle.mass=abc: 'vehicle.mass' must be a finite number, got 'abc'" --grid vehicle.mass=400,380,abc
expect_line sq-choice "sweep run p0001: --set sim.plant=nosuch: unknown sim.plant 'nosuch' (expected one of: bullet, bullet_hinge, reference, ode)" \
  --grid sim.plant=bullet,nosuch
expect_line sq-shape "sweep run p0001: --set vehicle.mass=[1,2]: 'vehicle.mass' must be a number" --grid 'vehicle.mass=400,[1,2]'
expect_line sq-rule "sweep run p0002: --set vehicle.wheel_mass=30: 'vehicle.wheel_mass' is too large: the mass carried includes the wheels" \
  --set vehicle.wheel_mass=30 --grid vehicle.mass=400,350,25
expect_line sq-period "sweep run p0002: $PAPER:43:9: 'controller.rate' must make the control period a whole number of physics steps (1 / (rate * dt) = 0.500000)" \
  --grid sim.dt=0.001,0.0005,0.002

# Single process, all cores.
"$TL" sweep "$PAPER" --out "$W/single" "${AXES[@]}" >"$W/single.log" 2>&1 || fail "single: exit $? ($(cat "$W/single.log"))"
[ -f "$W/single/sweep.csv" ] || fail "single: no sweep.csv"
rows=$(($(wc -l <"$W/single/sweep.csv") - 1))
[ "$rows" -eq 8 ] || fail "single: $rows rows, expected 8"
grep -q "runs/s" "$W/single.log" || fail "single: no progress line"
head -1 "$W/single/sweep.csv" | grep -q "^id,seed,road.mu,controller.model_error,arm,status,error,stopping_distance_m," ||
  fail "single: header $(head -1 "$W/single/sweep.csv")"
[ "$(grep -c ',ok,' "$W/single/sweep.csv")" -eq 8 ] || fail "single: not every run ok"
grep -q '^p0000-off,0,0.4,0,off,ok,' "$W/single/sweep.csv" || fail "single: first row $(sed -n 2p "$W/single/sweep.csv")"
grep -q '"controller": "none"' "$W/single/runs/p0000-off/summary.json" || fail "single: the off arm is not controller none"

# Three shards through GNU parallel, each into its own folder, then merge.
parallel -j2 "$TL" sweep "$PAPER" --out "$W/shard{}" "${AXES[@]}" --shard {}/3 -j1 --quiet ::: 0 1 2 ||
  fail "parallel shards: exit $?"
for i in 0 1 2; do [ ! -f "$W/shard$i/sweep.csv" ] || fail "shard $i wrote sweep.csv with only its slice"; done
"$TL" merge "$W/shard0" "$W/shard1" "$W/shard2" --out "$W/merged" --no-plots >"$W/merge.log" 2>&1 || fail "merge: exit $? ($(cat "$W/merge.log"))"
cmp "$W/single/sweep.csv" "$W/merged/sweep.csv" || fail "merged shards differ from the single-process sweep"
cmp "$W/single/manifest.json" "$W/merged/manifest.json" || fail "merged manifest differs"

# Shards sharing one folder, the slice taken from Slurm's array variables: the last one writes sweep.csv.
parallel -j2 env SLURM_ARRAY_TASK_ID={} SLURM_ARRAY_TASK_COUNT=3 "$TL" sweep "$PAPER" --out "$W/shared" "${AXES[@]}" -j1 --quiet ::: 0 1 2 ||
  fail "slurm shards: exit $?"
"$TL" merge "$W/shared" --no-plots --quiet || fail "merge shared: exit $?"
cmp "$W/single/sweep.csv" "$W/shared/sweep.csv" || fail "shared-folder shards differ from the single-process sweep"

# A merge with a shard missing says so (exit 1, status missing).
"$TL" merge "$W/shard0" "$W/shard1" --out "$W/partial" --no-plots --quiet 2>/dev/null
[ $? -eq 1 ] || fail "partial merge: expected exit 1"
grep -q ',missing,' "$W/partial/sweep.csv" || fail "partial merge: no missing rows"

# Resume: half the runs complete (shard 0/2), one run killed while writing its summary.
"$TL" sweep "$PAPER" --out "$W/resume" "${AXES[@]}" --shard 0/2 --quiet || fail "resume: first half exit $?"
done_before=$(ls "$W"/resume/runs/*/summary.json | wc -l)
[ "$done_before" -eq 4 ] || fail "resume: $done_before runs after the first half, expected 4"
stamp_before=$(stat -c '%n %i %y' "$W"/resume/runs/*/summary.json)
mkdir -p "$W/resume/runs/p0003-on"
echo '{"status": "ok", "trunc' >"$W/resume/runs/p0003-on/summary.json.part"  # as if killed mid-write
"$TL" sweep "$PAPER" --out "$W/resume" "${AXES[@]}" >"$W/resume.log" 2>&1 || fail "resume: exit $? ($(cat "$W/resume.log"))"
grep -q "4 run, 4 already complete" "$W/resume.log" || fail "resume: $(grep '^sweep:' "$W/resume.log")"
stamp_after=$(stat -c '%n %i %y' $(echo "$stamp_before" | cut -d' ' -f1))
[ "$stamp_before" = "$stamp_after" ] || fail "resume: complete runs were redone"
cmp "$W/single/sweep.csv" "$W/resume/sweep.csv" || fail "resumed sweep differs from the single-process sweep"
# Another sweep into the same folder is refused.
"$TL" sweep "$PAPER" --out "$W/resume" --grid road.mu=0.3,0.5 --set sim.duration=1.5 --quiet 2>"$W/other.log"
[ $? -eq 2 ] && grep -q "describes a different sweep" "$W/other.log" || fail "resume: a different sweep in the same folder was not refused"

# Poll a sweep folder until N runs are complete (at most 400 polls of PERIOD s).
wait_complete() {  # dir n period
  for _ in $(seq 400); do
    [ "$(ls "$1"/runs/*/summary.json 2>/dev/null | wc -l)" -ge "$2" ] && return
    sleep "$3"
  done
}

# Resume after a real kill: SIGKILL the sweep (the parent frozen first, then its running
# child, then the parent) once some runs are complete; the rerun must not redo them and
# must end with the same table as an uninterrupted sweep.
KAXES=(--grid road.mu=0.3,0.5,0.7,0.9 --grid controller.model_error=0,0.5 --set sim.duration=60
       --set driver.brake_torque=0 --set "expect={}" --no-plots --quiet)
"$TL" sweep "$PAPER" --out "$W/kref" "${KAXES[@]}" -j2 || fail "kill: reference sweep exit $?"
"$TL" sweep "$PAPER" --out "$W/killed" "${KAXES[@]}" -j1 &
kpid=$!
wait_complete "$W/killed" 2 0.02
kill -STOP "$kpid" 2>/dev/null
pkill -KILL -P "$kpid" 2>/dev/null
kill -KILL "$kpid" 2>/dev/null
wait "$kpid" 2>/dev/null
n_done=$(ls "$W"/killed/runs/*/summary.json 2>/dev/null | wc -l)
if [ "$n_done" -ge 2 ] && [ "$n_done" -lt 8 ]; then
  kstamps=$(stat -c '%n %i %y' "$W"/killed/runs/*/summary.json)
  klist=$(ls "$W"/killed/runs/*/summary.json)
  "$TL" sweep "$PAPER" --out "$W/killed" "${KAXES[@]}" -j2 >"$W/killed.log" 2>&1 || fail "kill: rerun exit $? ($(cat "$W/killed.log"))"
  [ "$kstamps" = "$(stat -c '%n %i %y' $klist)" ] || fail "kill: runs complete before the kill were redone"
  cmp "$W/kref/sweep.csv" "$W/killed/sweep.csv" || fail "kill: the resumed sweep differs from the uninterrupted one"
else
  fail "kill: $n_done of 8 runs complete at the kill (expected 2..7: the runs were too fast or too slow to interrupt)"
fi

# A worker killed in the middle of a run: that run is recorded with the signal, a new
# worker runs the rest, the sweep exits 1; the rerun completes it to the reference table.
# The kill must land inside a run: one that lands between two runs (or after the last,
# on a loaded machine) tests nothing, so such a try is repeated (at most 5 tries).
for try in 1 2 3 4 5; do
  rm -rf "$W/workerkill"
  "$TL" sweep "$PAPER" --out "$W/workerkill" "${KAXES[@]}" -j1 &
  spid=$!
  wait_complete "$W/workerkill" 1 0.01
  pkill -KILL -P "$spid" 2>/dev/null
  wait "$spid"
  rc=$?
  nerr=$(ls "$W"/workerkill/runs/*/error.txt 2>/dev/null | wc -l)
  ndone=$(ls "$W"/workerkill/runs/*/summary.json 2>/dev/null | wc -l)
  [ "$nerr" -eq 0 ] || break
  echo "worker kill, try $try: the kill came between runs or after the last ($ndone complete); again"
done
if [ "$nerr" -eq 1 ]; then
  [ $rc -eq 1 ] || fail "worker kill: exit $rc, expected 1"
  grep -q "terminated by signal 9 " "$W"/workerkill/runs/*/error.txt || fail "worker kill: $(cat "$W"/workerkill/runs/*/error.txt)"
  [ "$ndone" -eq 7 ] || fail "worker kill: $ndone runs complete, expected the other 7"
  "$TL" sweep "$PAPER" --out "$W/workerkill" "${KAXES[@]}" -j2 >/dev/null 2>&1 || fail "worker kill: rerun exit $?"
  cmp "$W/kref/sweep.csv" "$W/workerkill/sweep.csv" || fail "worker kill: the completed sweep differs from the reference"
else
  fail "worker kill: $nerr runs with an error, expected 1 (the kill came between runs or after the last: $ndone complete)"
fi

# Failing runs: an expectation that fails at one grid value (recorded as data), and a run
# whose folder cannot be written (an error recorded in error.txt); the others go on.
mkdir -p "$W/failing/runs/p0002/summary.json.part"  # a directory where the run must write a file
"$TL" sweep "$PAPER" --out "$W/failing" --grid "expect.max_slip.max=0.01,2,3" --set sim.duration=1.5 --no-plots -j2 >"$W/failing.log" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "failing: exit $rc, expected 1 ($(cat "$W/failing.log"))"
grep -q '^p0000,0,0.01,expectation_failed,"\?expectation failed: max_slip = ' "$W/failing/sweep.csv" || fail "failing: p0000 row $(grep '^p0000' "$W/failing/sweep.csv")"
grep -q '^p0001,0,2,ok,' "$W/failing/sweep.csv" || fail "failing: p0001 did not run ok"
grep -q '^p0002,0,3,error,.*cannot write' "$W/failing/sweep.csv" || fail "failing: p0002 row $(grep '^p0002' "$W/failing/sweep.csv")"
[ -f "$W/failing/runs/p0002/error.txt" ] || fail "failing: no error.txt"

# Runs share worker processes (one run after another): a run's time series from a
# sweep of -j1 (so the last run's worker has run all the others first) equals the
# same scenario run alone, byte for byte.
"$TL" sweep "$PAPER" --out "$W/shared-worker" --grid road.mu=0.3,0.6,0.9 --set sim.duration=1.5 --csv --no-plots -j1 --quiet ||
  fail "shared worker: exit $?"
"$TL" run "$PAPER" --set road.mu=0.9 --set sim.duration=1.5 --out "$W/alone" --quiet --no-plots ||
  fail "alone: exit $?"
cmp "$W/shared-worker/runs/p0002/timeseries.csv" "$W/alone/timeseries.csv" ||
  fail "a run in a worker after two others differs from the same run alone"

# Monte Carlo samples with a seed: the same seed gives the same table.
MC=(--samples 4 --seed 11 --vary "vehicle.mass=uniform(350,450)" --vary "controller.model_error=normal(0.25,0.05)" --set sim.duration=1.5 --no-plots -j2 --quiet)
"$TL" sweep "$PAPER" --out "$W/mc1" "${MC[@]}" || fail "mc: exit $?"
"$TL" sweep "$PAPER" --out "$W/mc2" "${MC[@]}" || fail "mc: exit $?"
cmp "$W/mc1/sweep.csv" "$W/mc2/sweep.csv" || fail "mc: the same seed gave different tables"
[ "$(cut -d, -f1 "$W/mc1/sweep.csv" | tr '\n' ' ')" = "id s0000 s0001 s0002 s0003 " ] || fail "mc: ids $(cut -d, -f1 "$W/mc1/sweep.csv")"

if [ $fails -ne 0 ]; then
  echo "$fails failures" >&2
  exit 1
fi
echo "sweep end to end: ok"
