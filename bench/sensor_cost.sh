#!/usr/bin/env bash
# The signal chain's cost (docs/sensors.md, "Speed"): instructions a physics step
# (callgrind, load-independent) and best-of-N wall time of whole runs, for
#   - the quarter car (the paper scenario) and the car (straight-dry-abs) with ideal
#     sensing, for one or two builds (before / after a change, alternated), and
#   - the car with the full chain (48-tooth rings, accelerometers, gyro, fusion
#     estimator, 2 ms ECU delay) against the same run with ideal sensing.
#   bash bench/sensor_cost.sh TL_AFTER [TL_BEFORE] [REPEATS=3]
set -eu
A=$1
BEF=${2:-}
N=${3:-3}
SRC=$(cd "$(dirname "$0")/.." && pwd)
PAPER="$SRC/scenarios/paper/elhadri-braking.yaml"
CAR="$SRC/scenarios/car/straight-dry-abs.yaml"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
CARSET=(--set sim.duration=3 --set sim.stop_speed=0 --set "expect={}" --set metrics.adhesion_utilisation=false)
SENS=(--set "sensors={seed: 1, wheel: {teeth: 48, noise: 0.02}, accel: {noise: 0.05, bias: 0.02}, lateral: {noise: 0.05}, yaw_rate: {noise: 0.002}, estimator: {type: fusion}}" --set controller.delay=0.002)
irefs() { valgrind --tool=callgrind --callgrind-out-file="$OUT/cg" "$@" 2>&1 >/dev/null | awk '/refs:/{gsub(",", "", $4); print $4}'; }
wall() {
  local best=1e9
  for _ in $(seq "$N"); do
    local t0 t1
    t0=$(date +%s%N); "$@" >/dev/null 2>&1 || true; t1=$(date +%s%N)
    best=$(awk -v a="$t0" -v b="$t1" -v c="$best" 'BEGIN{w = (b - a) / 1e9; print (w < c) ? w : c}')
    rm -rf "$OUT/run"
  done
  echo "$best"
}
per_step() {  # label steps tl args...
  local label=$1 steps=$2 tl=$3
  shift 3
  local s0 s1 w
  s1=$(irefs "$tl" run "$@" --out "$OUT/run" --quiet --no-csv); rm -rf "$OUT/run"
  s0=$(irefs "$tl" run "$@" --set sim.duration=0.001 --out "$OUT/run" --quiet --no-csv); rm -rf "$OUT/run"
  w=$(wall "$tl" run "$@" --out "$OUT/run" --quiet --no-csv)
  awk -v l="$label" -v a="$s1" -v b="$s0" -v n="$steps" -v w="$w" \
    'BEGIN{printf "| %s | %.2fk | %.3f s |\n", l, (a - b) / n / 1000, w}'
}
echo "| case | instructions a step (callgrind, start-up taken off) | wall, best of $N, start-up included |"
echo "|---|---:|---:|"
for tl in ${BEF:+"$BEF"} "$A"; do
  per_step "$tl: paper scenario, ideal" 4000 "$tl" "$PAPER" --set "expect={}"
  per_step "$tl: car braking 3 s, ideal" 3000 "$tl" "$CAR" "${CARSET[@]}"
done
per_step "$A: car braking 3 s, full signal chain" 3000 "$A" "$CAR" "${CARSET[@]}" "${SENS[@]}"
# The estimator of scenarios/sensors/ (pitch mode, coasting forces, confirmation over a travel).
SENS2=(--set "sensors={seed: 1, wheel: {teeth: 48, noise: 0.02}, accel: {noise: 0.05, bias: 0.02}, lateral: {noise: 0.05}, yaw_rate: {noise: 0.002}, estimator: {type: fusion, pitch_gradient: 4.8e-3, pitch_frequency: 1.35, pitch_damping: 0.36, coast_rolling: 0.0553, coast_drag: 3.03e-4, confirm_travel: 0.3}}" --set controller.delay=0.002)
per_step "$A: car braking 3 s, full signal chain, the scenarios' estimator" 3000 "$A" "$CAR" "${CARSET[@]}" "${SENS2[@]}"
# The least-squares offset over the roll (roll_fit) and the rolling slip: 1.5 s of rolling
# before the pedal, against the same run without them.
ROLL=(--set 'driver.brake_pedal=[[0,0],[1.5,0],[1.7,1.0]]')
SENS3=(--set "sensors={seed: 1, wheel: {teeth: 48, noise: 0.02}, accel: {noise: 0.05, bias: 0.02}, lateral: {noise: 0.05}, yaw_rate: {noise: 0.002}, estimator: {type: fusion, pitch_gradient: 4.8e-3, pitch_frequency: 1.35, pitch_damping: 0.36, coast_rolling: 0.0553, coast_drag: 3.03e-4, confirm_travel: 0.3, roll_fit: 1.0, roll_slip: 7.2e-4}}" --set controller.delay=0.002)
per_step "$A: car, 1.5 s rolling then braking, ideal" 3000 "$A" "$CAR" "${CARSET[@]}" "${ROLL[@]}"
per_step "$A: the same, the scenarios' estimator" 3000 "$A" "$CAR" "${CARSET[@]}" "${SENS2[@]}" "${ROLL[@]}"
per_step "$A: the same with roll_fit 1 s and roll_slip" 3000 "$A" "$CAR" "${CARSET[@]}" "${SENS3[@]}" "${ROLL[@]}"
per_step "$A: paper scenario, 48-tooth ring + accelerometer + fusion" 4000 "$A" "$PAPER" --set "expect={}" \
  --set "sensors={seed: 1, wheel: {teeth: 48}, accel: {noise: 0.05}}"
