# Sourced by the sensor figure scripts (seed_robustness.sh, hydraulic_smc_figure.sh), which take
#   SCRIPT TRACTIONLAB SOURCE_DIR WORK_DIR
# Sets TL, SRC, WORK (emptied) and fail=0; metric FILE KEY prints a number of a summary.json.
set -u
TL=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
fail=0
metric() {  # summary.json key -> value
  sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1" 2>/dev/null | head -1
}
