#!/usr/bin/env bash
# Fuzz the scenario loader (the sanitizer build's fuzz_scenario, TL_FUZZ=ON).
#   tests/fuzz/run.sh FUZZER [SECONDS] [WORKDIR]
#   e.g. tests/fuzz/run.sh build-asan/tests/fuzz/fuzz_scenario 3600 build-asan/fuzz
# 1. Replays each reproduction in tests/fuzz/corpus/ alone (pass / FAIL each).
# 2. Fuzzes for SECONDS (default 60) with the dictionary scenario.dict, from
#    scenarios/ (every library scenario), tests/fuzz/corpus/ and WORKDIR/corpus (new
#    inputs are kept there, so a second run goes on from the first), in fork mode
#    with -ignore_crashes=1: every crash, leak, timeout (10 s an input) or
#    out-of-memory (2 GB) is kept in WORKDIR/artifacts/ and the fuzzing goes on, so
#    one run shows every finding.
# 3. Replays each artifact and prints the findings, grouped by their first report line.
# Exit status 1 if a reproduction or the fuzzing found anything, else 0.
# Reproduce one finding: FUZZER WORKDIR/artifacts/crash-...
set -uo pipefail
fuzzer="$(realpath "${1:?usage: run.sh FUZZER [SECONDS] [WORKDIR]}")"
seconds="${2:-60}"
work="${3:-$(dirname "$fuzzer")/fuzz-work}"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
rm -rf "$work/artifacts"  # this run's findings only; the corpus is kept
mkdir -p "$work/corpus" "$work/artifacts"
[ -f "$src/.ci/sanitize-env.sh" ] && source "$src/.ci/sanitize-env.sh"

# The first line of a report: the sanitizer's, std::terminate's, or the harness's.
first_report_line() {
  grep -m1 -E 'ERROR: (Address|Leak|UndefinedBehavior)Sanitizer|runtime error:|terminate called|^fuzz_scenario: |ALARM|out-of-memory|deadly signal' "$1" |
    sed -E 's/==[0-9]+==//; s/0x[0-9a-f]+/0x.../g'
}

found=0
echo "== reproductions ($src/tests/fuzz/corpus)"
for f in "$src"/tests/fuzz/corpus/*; do
  log="$work/replay-$(basename "$f").log"
  if "$fuzzer" -timeout=10 "$f" >"$log" 2>&1; then
    echo "  pass  $(basename "$f")"
  else
    echo "  FAIL  $(basename "$f"): $(first_report_line "$log")"
    found=1
  fi
done

echo "== fuzzing ${seconds} s (artifacts: $work/artifacts)"
"$fuzzer" -fork=1 -ignore_crashes=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -dict="$src/tests/fuzz/scenario.dict" -artifact_prefix="$work/artifacts/" "$work/corpus" "$src/tests/fuzz/corpus" "$src/scenarios" \
  >"$work/fuzz.log" 2>&1
echo "  $(grep -E '^#[0-9]+' "$work/fuzz.log" | tail -1)"
n="$(ls "$work/artifacts" | wc -l)"
if [ "$n" -gt 0 ]; then
  found=1
  echo "  $n artifacts (the crashing reproductions among them); findings (count, first report line):"
  for a in "$work"/artifacts/*; do
    "$fuzzer" -timeout=10 "$a" >"$work/last-replay.log" 2>&1
    echo "$(first_report_line "$work/last-replay.log")"
  done | sort | uniq -c | sed 's/^/   /'
  echo "  replay one: $fuzzer ARTIFACT  (log of the run: $work/fuzz.log)"
else
  echo "  nothing found"
fi
exit "$found"
