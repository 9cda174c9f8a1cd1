#!/usr/bin/env bash
# Issue 12's figure over sensor seeds: the reference-speed estimate within 3 % of the true
# speed above 5 km/h (`vref_max_error`) in full ABS braking with 48-tooth rings and an
# accelerometer of 0.05 m/s^2 rms, for sensors.seed = 1..8, on every car stop (dry, wet,
# snow x adaptive_smc, rule_based, bang_bang), and within 1 % in steady braking
# (docs/sensors.md, "Robustness to the sensor seed"). The noise is the only random source; a
# seed changes the accelerometer's noise, and with it the offset the estimator fits while rolling.
# Also through the hydraulic modulator: adaptive_smc's dry, wet and snow stops of
# scenarios/hydraulic/sensors-car-ROAD-adaptive-smc.yaml (est5's estimator, the 2 s roll), 3 %
# for seeds 1..8, with a control run (wet, seed 1, the estimator and 0.5 s roll those files had
# before: 7.01 %) that must stay over 3 %.
#   seed_robustness.sh TRACTIONLAB SOURCE_DIR WORK_DIR
. "$(dirname "$0")/common.sh"  # TL SRC WORK, fail, metric
check() {  # label scenario seed bound extra-args...
  local label=$1 scn=$2 seed=$3 bound=$4
  shift 4
  local out="$WORK/$label-$seed" file="$SRC/scenarios/sensors/$scn.yaml"
  case $scn in */*) file="$SRC/scenarios/$scn.yaml";; esac  # a path under scenarios/: hydraulic/NAME
  "$TL" run "$file" --set sensors.seed="$seed" "$@" --set "expect={}" \
    --no-csv --quiet --out "$out" >/dev/null 2>&1
  local rc=$?
  local e
  e=$(metric "$out/summary.json" vref_max_error)
  if [ $rc -ne 0 ] || [ -z "$e" ]; then
    echo "FAIL $label seed $seed: run failed (exit $rc)"
    fail=1
    return 2
  fi
  if awk -v e="$e" -v b="$bound" 'BEGIN{exit !(e < b)}'; then
    echo "ok   $label seed $seed: vref_max_error $e < $bound"
    return 0
  fi
  echo "over $label seed $seed: vref_max_error $e >= $bound"
  return 1
}
for scn in car-dry-adaptive-smc car-dry-bang-bang car-dry-rule-based car-wet-adaptive-smc car-wet-bang-bang \
           car-wet-rule-based car-snow-adaptive-smc car-snow-bang-bang car-snow-rule-based; do
  for seed in 1 2 3 4 5 6 7 8; do
    check "$scn" "$scn" "$seed" 0.03 || fail=1
  done
done
for seed in 1 2 3 4 5 6 7 8; do
  check car-steady-braking car-steady-braking "$seed" 0.01 || fail=1
done
for road in dry wet snow; do
  for seed in 1 2 3 4 5 6 7 8; do
    check "hydraulic-$road-adaptive-smc" "hydraulic/sensors-car-$road-adaptive-smc" "$seed" 0.03 || fail=1
  done
done
# The check can fail: the snow bang_bang stop with seed 2 and est3's estimator (the pitch model
# without the weight's moment, the suspension line and the tilt; the offset from the 1 Hz loop, no
# rolling slip) is over 3 % (5.29 %, docs/sensors.md). If it came under, the check measures nothing.
if check control-snow-bang-bang car-snow-bang-bang 2 0.03 --set sensors.estimator.pitch_gradient=4.8e-3 \
  --set sensors.estimator.pitch_frequency=1.35 --set sensors.estimator.pitch_damping=0.36 \
  --set sensors.estimator.pitch_spring_share=0 --set sensors.estimator.pitch_tilt=false \
  --set sensors.estimator.roll_slip=0 --set sensors.estimator.roll_fit=0; then
  echo "FAIL: the control run (snow bang_bang, seed 2, est3's estimator) is under 3 %: see docs/sensors.md"
  fail=1
fi
# The hydraulic check can fail: the wet stop with the estimator set and the 0.5 s roll its file
# had before est5 (docs/sensors.md) is over 3 % (7.01 %). If it came under, it measures nothing.
if check control-hydraulic-wet hydraulic/sensors-car-wet-adaptive-smc 1 0.03 \
  --set "driver.brake_pedal=[[0, 0], [0.5, 0], [0.7, 1.0]]" --set "sensors.estimator={type: fusion, \
pitch_gradient: 4.8e-3, pitch_frequency: 1.35, pitch_damping: 0.36, coast_rolling: 0.0553, coast_drag: 3.03e-4, \
confirm_travel: 0.3}"; then
  echo "FAIL: the control run (hydraulic wet adaptive_smc, seed 1, the 0.5 s roll and the old estimator) is under 3 %"
  fail=1
fi
exit $fail
