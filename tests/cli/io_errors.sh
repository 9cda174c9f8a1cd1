#!/usr/bin/env bash
# The CLI's outputs against hostile names and failing disks, and its exit-code
# table (src/cli/exit_codes.hpp):
#  - an --out folder whose name is shell and gnuplot syntax works, figures included,
#    and runs nothing (no shell, names quoted for gnuplot);
#  - a symlink planted at DIR/timeseries.csv.part does not make a run write its target;
#  - --out that is a file, a folder that cannot be written, a full disk, stdout to
#    /dev/full: exit 4 with a message;
#  - every row of the table: 0 ok, 1 expectation failed, 2 bad input, 3 non-finite,
#    4 I/O failure, 5 internal error (out of memory).
# Usage: io_errors.sh TRACTIONLAB SOURCE_DIR WORK_DIR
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
have_gnuplot=0
command -v gnuplot >/dev/null 2>&1 && have_gnuplot=1

# expect NAME CODE PATTERN ARGS...: exit status CODE, stdout+stderr matching PATTERN (grep -E).
expect() {
  local name=$1 code=$2 pattern=$3
  shift 3
  "$TL" "$@" >"$W/$name.log" 2>&1
  local rc=$?
  [ $rc -eq "$code" ] || fail "$name: exit $rc, expected $code ($(head -c 600 "$W/$name.log"))"
  [ -z "$pattern" ] || grep -qE -- "$pattern" "$W/$name.log" || fail "$name: output does not match '$pattern': $(head -c 600 "$W/$name.log")"
}

# 1. Shell injection through --out: the reproduction's name, and one with every quote,
#    a backquote, $( ), ';' and a newline. compare writes its figures; nothing runs.
for out in "x'; touch PWNED; echo '" $'q"`touch PWNED`$(touch PWNED);\nnl\\'"'"; do
  rm -f PWNED
  "$TL" compare "$PAPER" "${SHORT[@]}" --out "$out" --quiet >"$W/inject.log" 2>&1 ||
    fail "inject: exit $? for --out $(printf %q "$out") ($(cat "$W/inject.log"))"
  [ ! -e PWNED ] || fail "inject: --out $(printf %q "$out") ran a command (PWNED exists)"
  for f in on/timeseries.csv off/summary.json comparison.json comparison.md; do
    [ -f "$out/$f" ] || fail "inject: $(printf %q "$out")/$f missing"
  done
  if [ $have_gnuplot = 1 ]; then
    for f in speeds slip brake_torque control mu force; do
      [ -s "$out/plots/$f.png" ] || fail "inject: $(printf %q "$out")/plots/$f.png missing"
    done
  fi
done
[ $have_gnuplot = 1 ] || echo "note: gnuplot not installed, the figures of the injection case are not checked"

# The reproduction as a scenario name (default --out results/<name>-compare); the
# loader may refuse such a name (exit 2), but nothing may run either way.
sed 's/^name: .*/name: "x'"'"'; touch PWNED; echo '"'"'`touch PWNED`"/' "$PAPER" >"$W/evil.yaml"
rm -f PWNED
"$TL" compare "$W/evil.yaml" "${SHORT[@]}" --quiet >"$W/evil.log" 2>&1
rc=$?
[ $rc -eq 0 ] || [ $rc -eq 2 ] || fail "evil name: exit $rc ($(cat "$W/evil.log"))"
[ ! -e PWNED ] || fail "evil name: a command ran (PWNED exists)"

# A fake gnuplot first on PATH: it is given the script as one argument, whatever the
# folder's name, and its failure is an I/O failure naming the log.
mkdir -p fakebin
printf '#!/bin/sh\nprintf "%%s\\n" "$#" "$1" >"%s/fake-args"\necho "fake gnuplot error" >&2\nexit 1\n' "$W" >fakebin/gnuplot
chmod +x fakebin/gnuplot
PATH="$W/fakebin:$PATH" expect fake-gnuplot 4 "gnuplot failed; see .*a;b'c/plots/gnuplot.log" \
  compare "$PAPER" "${SHORT[@]}" --out "a;b'c" --quiet
[ "$(head -1 fake-args 2>/dev/null)" = 1 ] || fail "fake gnuplot: not exactly one argument: $(cat fake-args)"
[ "$(sed -n 2p fake-args 2>/dev/null)" = "./a;b'c/plots/figures.gp" ] || fail "fake gnuplot: argument $(sed -n 2p fake-args)"
grep -q "fake gnuplot error" "a;b'c/plots/gnuplot.log" || fail "fake gnuplot: its stderr is not in gnuplot.log"

# 2. A symlink planted where the run writes its temporary files.
mkdir -p planted
echo precious >target
ln -s "$W/target" planted/timeseries.csv.part
ln -s "$W/target" planted/summary.json.part
expect planted 0 "" run "$PAPER" "${SHORT[@]}" --out planted --quiet
[ "$(cat target)" = precious ] || fail "planted: the link's target was written: $(head -c 200 target)"
[ -f planted/timeseries.csv ] && [ ! -L planted/timeseries.csv ] || fail "planted: no regular timeseries.csv"
[ -f planted/summary.json ] && [ ! -L planted/summary.json ] || fail "planted: no regular summary.json"
[ ! -e planted/timeseries.csv.part ] && [ ! -L planted/timeseries.csv.part ] || fail "planted: the .part is left"

# 3. Outputs that cannot be written: exit 4, the path named.
touch afile
expect out-is-file 4 "cannot create directories: .*\[afile\]" run "$PAPER" "${SHORT[@]}" --out afile --quiet
expect out-under-file 4 "\[afile/sub/on\]" compare "$PAPER" "${SHORT[@]}" --out afile/sub --quiet
expect sweep-out-is-file 4 "^tractionlab sweep: .*\[afile\]" sweep "$PAPER" "${SHORT[@]}" --grid road.mu=0.4,0.8 --out afile --quiet
"$TL" sweep "$PAPER" "${SHORT[@]}" --grid road.mu=0.4,0.8 --out sw --quiet --no-plots -j1 || fail "sweep sw: exit $?"
expect merge-out-is-file 4 "^tractionlab merge: .*\[afile\]" merge sw --out afile --quiet
# A folder that exists but takes no files (read-only for root too).
expect read-only-proc 4 "cannot write /proc/self/timeseries.csv.part" run "$PAPER" "${SHORT[@]}" --out /proc/self --quiet
if [ "$(id -u)" -ne 0 ]; then
  mkdir -p ro && chmod 555 ro
  expect read-only-dir 4 "cannot write ro/timeseries.csv.part" run "$PAPER" "${SHORT[@]}" --out ro --quiet
  chmod 755 ro
else
  echo "note: running as root, where permissions do not stop writes: the chmod 555 --out case is skipped (/proc/self covers it)"
fi
# A full disk: file size limited (SIGXFSZ ignored, so the write fails with EFBIG).
(
  ulimit -f 64
  trap '' XFSZ
  "$TL" run "$PAPER" --out big --quiet >"$W/fsize.log" 2>&1
  echo $? >"$W/fsize.rc"
)
[ "$(cat fsize.rc)" = 4 ] || fail "file size limit: exit $(cat fsize.rc), expected 4 ($(cat fsize.log))"
grep -q "error writing big/timeseries.csv.part" fsize.log || fail "file size limit: $(cat fsize.log)"
[ ! -e big/timeseries.csv ] && [ ! -e big/timeseries.csv.part ] || fail "file size limit: a partial time series is left"

# 4. Standard output that cannot be written.
for args in "run $PAPER --set sim.duration=0.5 --set expect={} --out devfull" "check $PAPER" "--help" \
            "sweep $PAPER --grid road.mu=0.4,0.8 --dry-run"; do
  # shellcheck disable=SC2086
  "$TL" $args >/dev/full 2>"$W/devfull.log"
  rc=$?
  [ $rc -eq 4 ] || fail "stdout /dev/full ($args): exit $rc, expected 4"
  grep -q "tractionlab: error writing the standard output: No space left on device" devfull.log ||
    fail "stdout /dev/full ($args): $(cat devfull.log)"
done
"$TL" check "$PAPER" >&- 2>"$W/closed.log"
[ $? -eq 4 ] || fail "stdout closed: expected exit 4 ($(cat closed.log))"
"$TL" run "$PAPER" "${SHORT[@]}" --out quiet-full --quiet >/dev/full || fail "--quiet prints nothing: /dev/full must not matter"

# 5. The table, one row each.
expect code0 0 "slip within band" run "$PAPER" "${SHORT[@]}" --out ok
expect code1 1 "expectation failed: max_slip" run "$PAPER" --set sim.duration=0.5 --set "expect={max_slip: {max: 0.0001}}" --out failing --quiet
expect code2 2 "unknown key 'muu'" run "$PAPER" --set road.muu=1 --out bad
[ ! -e bad ] || fail "code2: bad input wrote $W/bad"
expect code2-usage 2 "unknown option '--outt'" run "$PAPER" --outt x
expect code3 3 "non-finite" run "$PAPER" --set sim.plant=ode --set vehicle.mass=1e-300 --set vehicle.wheel_mass=1e-301 --out nonfinite --quiet
expect code4 4 "cannot create directories" run "$PAPER" "${SHORT[@]}" --out afile/x --quiet
# Out of memory: 5e6 grid values in 100 MB of address space (std::bad_alloc, once a crash).
# Not under AddressSanitizer: its shadow memory needs terabytes of address space, so
# ulimit -v stops the sanitizer itself, not the program.
if [ -n "${ASAN_OPTIONS:-}" ]; then
  echo "out of memory: skipped under AddressSanitizer (ulimit -v cannot limit an ASan process)"
else
  (
    ulimit -v 100000
    "$TL" sweep "$PAPER" --grid road.mu=0:1:2e-7 --dry-run >/dev/null 2>"$W/oom.log"
    echo $? >"$W/oom.rc"
  )
  [ "$(cat oom.rc)" = 5 ] || fail "out of memory: exit $(cat oom.rc), expected 5 ($(cat oom.log))"
  grep -q "^tractionlab sweep: out of memory (std::bad_alloc)" oom.log || fail "out of memory: $(cat oom.log)"
fi
"$TL" --help | grep -q "4 I/O failure" || fail "usage: exit status 4 not described"
"$TL" --help | grep -q "5 internal error" || fail "usage: exit status 5 not described"

if [ $fails -ne 0 ]; then
  echo "$fails failures" >&2
  exit 1
fi
echo "cli io errors: ok"
