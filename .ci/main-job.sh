#!/usr/bin/env bash
# The main job: the paper's braking manoeuvre, ABS on against ABS off, with the
# report, the figures, rendered frames (side by side) and a video, in
# results/elhadri-braking/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$TL_ROOT"
out="${1:-results/elhadri-braking}"
rm -rf "$out/frames"
args=(--out "$out" --frames "$out/frames")
command -v ffmpeg >/dev/null 2>&1 && args+=(--video "$out/abs-on-vs-off.mp4")
"$TL_BUILD/src/tractionlab" compare scenarios/paper/elhadri-braking.yaml "${args[@]}" ${TL_MAIN_JOB_ARGS:-}
mkdir -p docs/img && cp "$out/frames/frame_000060.png" docs/img/main-job.png   # the README's picture: t = 2 s at 30 frames/s
echo "report: $out/comparison.md   figures: $out/plots/   frames: $out/frames/"
