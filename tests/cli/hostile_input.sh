#!/usr/bin/env bash
# The audit's reproductions of hostile scenario input (the project's issue 10,
# items 1, 3, 5, 6, 7, 8, 11), through the CLI: each is bad input (exit 2) with a
# message naming FILE:LINE:COL or the --set override, no crash, and nothing written.
# Usage: hostile_input.sh TRACTIONLAB SOURCE_DIR WORK_DIR
set -u
TL=$1
SRC=$2
W=$3
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
CAR="$SRC/scenarios/car/straight-dry-abs.yaml"
rm -rf "$W"
mkdir -p "$W/results"
cd "$W" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# bad NAME PATTERN ARGS...: exit 2, the message matches PATTERN, no output folder.
bad() {
  local name=$1 pattern=$2
  shift 2
  "$TL" "$@" --out "$W/$name-out" >"$W/$name.log" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2: $(head -c 400 "$W/$name.log")"
  grep -qE -- "$pattern" "$W/$name.log" || fail "$name: message does not match '$pattern': $(head -c 400 "$W/$name.log")"
  [ ! -e "$W/$name-out" ] || fail "$name: bad input wrote $W/$name-out"
}
with() {  # with FILE FROM TO: the scenario with one line replaced, into $W/FILE
  sed "s|$2|$3|" "$PAPER" >"$W/$1"
  grep -q -- "$3" "$W/$1" || fail "with $1: '$2' not found in the paper scenario"
}

# 1. A hex float: one number parser, no uncaught exception (was: abort, exit 134).
with hex.yaml "slip_ref: 0.15" "slip_ref: 0x1p-3"
bad hex-file "hex.yaml:[0-9]+:[0-9]+: 'controller.slip_ref' must be a finite number, got '0x1p-3'" run "$W/hex.yaml"
bad hex-set "^--set controller.slip_ref=0x0.2p0: " run "$PAPER" --set controller.slip_ref=0x0.2p0
bad hex-compare "must be a finite number" compare "$PAPER" --set road.mu=0x1p-1 --no-plots
bad hex-rear "controller.rear.slip_ref' must be a finite number" check "$CAR" --set "controller.rear={slip_ref: 0x1p-3}"

# 3. A name is an identifier: no escape from results/, no empty name, valid UTF-8.
tag="ESCAPED-$$"
for n in "../../../$tag" "/tmp/$tag" "a/b" ""; do
  with name.yaml "^name: elhadri-braking" "name: '$n'"
  "$TL" run "$W/name.yaml" --quiet >"$W/name.log" 2>&1
  rc=$?
  [ $rc -eq 2 ] || fail "name '$n': exit $rc, expected 2"
  grep -qE "name.yaml:[0-9]+:[0-9]+: 'name' " "$W/name.log" || fail "name '$n': $(cat "$W/name.log")"
done
[ ! -e "$W/../$tag" ] && [ ! -e "/tmp/$tag" ] || fail "a name escaped the results folder"
printf 'name: bad\xff\n' >"$W/utf.yaml"
sed -n '/^description/,$p' "$PAPER" >>"$W/utf.yaml"
"$TL" check "$W/utf.yaml" >"$W/utf.log" 2>&1
[ $? -eq 2 ] && grep -q "not valid UTF-8\|not valid YAML" "$W/utf.log" || fail "invalid UTF-8 name: $(cat "$W/utf.log")"

# 5. A checkerboard too fine for its area: refused (was: undefined behaviour).
bad checker "'road.areas\[0\].checkerboard.size' is too small" run "$CAR" \
  --set "road.areas=[{x: [0, 200], y: [-5, 5], checkerboard: {size: 5e-324, mu: [0.3, 0.9]}}]"

# 6. Values beyond any physical scale: refused before anything runs (was: nan columns, exit 1).
bad hugeK "^--set controller.K=1e308: 'controller.K' must lie in \[-1e9, 1e9\]" run "$PAPER" --set controller.K=1e308
bad hugeM "^--set vehicle.mass=1e308: " run "$PAPER" --set vehicle.mass=1e308

# 7. What cannot be honoured: a control or output period longer than the run, a frame rate above the step rate.
bad rate "'controller.rate' is too low" run "$PAPER" --set controller.rate=1e-300
bad rate2 "'controller.rate' is too low" run "$PAPER" --set controller.rate=1e-10
bad outrate "'sim.output_rate' is too low" run "$PAPER" --set sim.output_rate=1e-300
bad fps "'render.fps' must be at most 1 / sim.dt" run "$PAPER" --set "render={fps: 1e9}"

# 8. One document per file.
{ cat "$PAPER"; printf -- '---\nname: [broken\n'; } >"$W/two.yaml"
bad two-invalid "two.yaml:[0-9]+:[0-9]+: " run "$W/two.yaml"
{ cat "$PAPER"; printf -- '---\nname: other\n'; } >"$W/two2.yaml"
bad two-valid "two2.yaml:[0-9]+:[0-9]+: a second YAML document" run "$W/two2.yaml"

# 11. An override's error names the override.
bad loc1 "^--set expect.nosuch.min=1: unknown key 'nosuch' in 'expect'" run "$PAPER" --set expect.nosuch.min=1
bad loc2 "^--set a.=1: empty key in path" run "$PAPER" --set a.=1
bad loc3 "^--set sim.dt=1e-300: 'sim.duration' / 'sim.dt' exceeds 1e9 steps" run "$PAPER" --set sim.dt=1e-300

# Another controller's key names the type it belongs to (issue 9).
bad ctrl "^--set controller.K=300: 'controller.K' belongs to type adaptive_smc" check "$PAPER" \
  --set controller.type=bang_bang --set controller.K=300

if [ $fails -ne 0 ]; then
  echo "$fails failure(s)" >&2
  exit 1
fi
echo "hostile input: every reproduction refused with its message"
