#!/usr/bin/env bash
# The renderer module beside the executable: a module built from other sources
# (a stale libtractionlab_frames.so, here a foreign shared library) is refused with
# exit 2 naming it, never called (that crashed: a segmentation fault); the build's
# own module works; no module at all is refused (exit 2).
# Usage: frames_module.sh TRACTIONLAB MODULE SOURCE_DIR WORK_DIR
set -u
TL=$1
MOD=$2
SRC=$3
W=$4
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
ARGS=(run "$PAPER" --set sim.duration=0.1 --set "expect={}" --set "render={fps: 10, width: 64, height: 48}" --no-csv --quiet)
rm -rf "$W"
mkdir -p "$W/bin"
cd "$W" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
cp "$TL" bin/tractionlab
bin/tractionlab "${ARGS[@]}" --frames none --out o1 >none.log 2>&1
[ $? -eq 2 ] && grep -q "cannot load the renderer module $W/bin/libtractionlab_frames.so" none.log || fail "no module: $(cat none.log)"
foreign=$(ldd "$TL" | awk '$1 ~ /^libm\.so/ { print $3; exit }')
cp "$foreign" bin/libtractionlab_frames.so
bin/tractionlab "${ARGS[@]}" --frames foreign --out o2 >foreign.log 2>&1
rc=$?
[ $rc -eq 2 ] || fail "foreign module: exit $rc, expected 2 ($(cat foreign.log))"
grep -q "the renderer module $W/bin/libtractionlab_frames.so was built from other sources than this tractionlab" foreign.log ||
  fail "foreign module: $(cat foreign.log)"
cp "$MOD" bin/libtractionlab_frames.so
bin/tractionlab "${ARGS[@]}" --frames own --out o3 >own.log 2>&1 || fail "own module: exit $? ($(cat own.log))"
[ -f own/frame_000000.png ] || fail "own module: no frame ($(cat own.log))"
if [ $fails -ne 0 ]; then
  echo "$fails failures" >&2
  exit 1
fi
echo "cli frames module: ok"
