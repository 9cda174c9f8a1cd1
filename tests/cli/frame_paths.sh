#!/usr/bin/env bash
# Frames and videos are written where they are asked to be and nowhere else:
# - a symlink planted at a frame's name (or at its temporary NAME.part) is replaced,
#   never followed: the file it points to is unchanged, the frame is a regular file;
# - no NAME.part is left behind after a run;
# - a --video path that ffmpeg would read as a protocol ("pipe:1.mp4") or an option
#   ("-v.mp4") is a file of that name; nothing goes to stdout.
# Usage: frame_paths.sh TRACTIONLAB SOURCE_DIR WORK_DIR
set -u
TL=$1
SRC=$2
W=$3
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
ARGS=(run "$PAPER" --set sim.duration=0.1 --set "expect={}" --set "render={fps: 10, width: 64, height: 48}" --no-csv --quiet)
rm -rf "$W"
mkdir -p "$W/fr"
cd "$W" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

echo "precious" >target0
echo "precious" >target1
ln -s "$W/target0" fr/frame_000000.png
ln -s "$W/target1" fr/frame_000001.png.part
"$TL" "${ARGS[@]}" --frames fr --out o1 >frames.log 2>&1 || fail "frames: exit $? ($(cat frames.log))"
[ "$(cat target0)" = precious ] || fail "a symlink at frame_000000.png was followed: its target was overwritten"
[ "$(cat target1)" = precious ] || fail "a symlink at frame_000001.png.part was followed: its target was overwritten"
[ -f fr/frame_000000.png ] && [ ! -L fr/frame_000000.png ] || fail "frame_000000.png is not a regular file"
[ -f fr/frame_000001.png ] && [ ! -L fr/frame_000001.png ] || fail "frame_000001.png is not a regular file"
n=$(find fr -name 'frame_*.png' | wc -l)
[ "$n" -eq 2 ] || fail "expected 2 frames (0.1 s at 10 frames/s, both ends), found $n"
parts=$(find fr -name '*.part' | wc -l)
[ "$parts" -eq 0 ] || fail "$parts .part files left in the frame folder"
head -c 8 fr/frame_000000.png | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || fail "frame_000000.png is not a PNG"

if command -v ffmpeg >/dev/null 2>&1; then
  for name in 'pipe:1.mp4' '-v.mp4'; do
    "$TL" "${ARGS[@]}" --video "./$name" --out o2 >video.out 2>video.err || fail "video $name: exit $? ($(cat video.err))"
    [ -s "./$name" ] || fail "video $name: no file of that name ($(cat video.err))"
    [ ! -s video.out ] || fail "video $name: $(wc -c <video.out) bytes went to stdout"
  done
  # The same through a path given without ./ (ffmpeg sees the name itself).
  mkdir -p v && cd v || exit 1
  "$TL" "${ARGS[@]}" --video 'pipe:1.mp4' --out ../o3 >video.out 2>video.err || fail "video pipe:1.mp4: exit $? ($(cat video.err))"
  [ -s 'pipe:1.mp4' ] || fail "video pipe:1.mp4 (bare): no file of that name ($(cat video.err))"
  [ ! -s video.out ] || fail "video pipe:1.mp4 (bare): $(wc -c <video.out) bytes went to stdout"
  cd ..
else
  echo "ffmpeg not installed: the video half is skipped"
fi
if [ $fails -ne 0 ]; then
  echo "$fails failures" >&2
  exit 1
fi
echo "cli frame paths: ok"
