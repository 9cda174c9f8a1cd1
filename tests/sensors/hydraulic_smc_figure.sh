#!/usr/bin/env bash
# Issue 12's figure for the adaptive SMC through the hydraulic modulator with real sensors
# (scenarios/hydraulic/sensors-car-ROAD-adaptive-smc.yaml, docs/brakes.md "Real sensors and the
# modulator"), for sensors.seed = 1..4:
# - dry, wet, snow: the stop within 5 % of the same law (the scenario's own controller: section)
#   with ideal sensing and torque actuation (scenarios/hydraulic/car-ROAD-adaptive-smc.yaml with
#   that controller and brakes.actuator=torque). The reference is the shortest of that run, the
#   same run without the low-speed hold keys, and that file's own law (layer 0.5, none of the
#   low-speed keys) with torque actuation, so no key can lengthen its own yardstick. Each of the
#   three brakes with the scenario's own pedal (driver.brake_pedal: its 2 s roll), so both sides
#   brake from the same speed.
# - all five (dry, wet, snow, split-mu, mu-jump): no wheel locked while its law is active.
# A control run (snow, seed 1, without hold_speed) must lock a wheel, or the check measures nothing
# (since the 2 s roll and est5's estimator the wet seed 3 run without the hold, the control before,
# no longer locks: none of wet seeds 1-8 does; snow seed 1 locks 0.090 s, docs/sensors.md).
# Known miss: dry, where the stop is 5.1 % over the plain law's ideal torque stop (docs/sensors.md,
# "The hydraulic scenarios with est5"; where the 1.94 m go: "Where the dry stop loses its 1.94 m",
# 1.61 m of it the master cylinder's pedal ramp and the inlet orifice, which no valve state recovers):
# it passes only while exactly its 5 % fails and nothing locks, so a fix shows (take it out of
# known_miss then).
#   hydraulic_smc_figure.sh TRACTIONLAB SOURCE_DIR WORK_DIR
. "$(dirname "$0")/common.sh"  # TL SRC WORK, fail, metric
known_miss="dry"
ctrl() {  # the scenario's controller: flow mapping
  sed -n 's/^controller: *\({.*}\).*/\1/p' "$SRC/scenarios/hydraulic/sensors-car-$1-adaptive-smc.yaml"
}
pedal() {  # the scenario's driver.brake_pedal: flow sequence
  sed -n 's/^  brake_pedal: *\(\[\[[^#]*\]\]\).*/\1/p' "$SRC/scenarios/hydraulic/sensors-car-$1-adaptive-smc.yaml"
}
nohold() {  # a controller mapping without the hold keys
  echo "$1" | sed -e 's/ *hold_speed: *[^,}]*,\{0,1\}//' -e 's/ *hold_fraction: *[^,}]*,\{0,1\}//' -e 's/, *}/}/'
}
run() {  # out scenario args... -> prints stopping_distance_m lock_time_active_s, or nothing
  local out=$1 scn=$2
  shift 2
  "$TL" run "$scn" "$@" --set "expect={}" --no-csv --quiet --out "$out" >/dev/null 2>&1 || return 1
  local d l
  d=$(metric "$out/summary.json" stopping_distance_m)
  l=$(metric "$out/summary.json" lock_time_active_s)
  [ -n "$d" ] && [ -n "$l" ] && echo "$d $l"
}
for road in dry wet snow split-mu mu-jump; do
  c=$(ctrl "$road")
  if [ -z "$c" ]; then echo "FAIL $road: no controller line"; fail=1; continue; fi
  limit=""
  case $road in dry|wet|snow)
    p=$(pedal "$road")
    if [ -z "$p" ]; then echo "FAIL $road: no brake_pedal line"; fail=1; continue; fi
    i1=$(run "$WORK/ideal-$road" "$SRC/scenarios/hydraulic/car-$road-adaptive-smc.yaml" --set "controller=$c" \
         --set brakes.actuator=torque --set "driver.brake_pedal=$p") || { echo "FAIL $road: ideal run failed"; fail=1; continue; }
    i2=$(run "$WORK/ideal-nohold-$road" "$SRC/scenarios/hydraulic/car-$road-adaptive-smc.yaml" \
         --set "controller=$(nohold "$c")" --set brakes.actuator=torque --set "driver.brake_pedal=$p") ||
      { echo "FAIL $road: ideal run (no hold) failed"; fail=1; continue; }
    i3=$(run "$WORK/ideal-plain-$road" "$SRC/scenarios/hydraulic/car-$road-adaptive-smc.yaml" \
         --set brakes.actuator=torque --set "driver.brake_pedal=$p") || { echo "FAIL $road: ideal run (plain law) failed"; fail=1; continue; }
    limit=$(awk -v a="${i1% *}" -v b="${i2% *}" -v c="${i3% *}" \
            'BEGIN{m = a < b ? a : b; m = m < c ? m : c; printf "%.6f", 1.05 * m}')
    echo "     $road ideal+torque: ${i1% *} m (without the hold: ${i2% *} m; the plain law: ${i3% *} m), limit $limit m";;
  esac
  for seed in 1 2 3 4; do
    r=$(run "$WORK/$road-$seed" "$SRC/scenarios/hydraulic/sensors-car-$road-adaptive-smc.yaml" --set sensors.seed="$seed") ||
      { echo "FAIL $road seed $seed: run failed"; fail=1; continue; }
    d=${r% *} l=${r#* }
    ok=1 over=0
    awk -v l="$l" 'BEGIN{exit !(l == 0)}' || ok=0
    [ -n "$limit" ] && { awk -v d="$d" -v m="$limit" 'BEGIN{exit !(d <= m)}' || over=1; }
    case " $known_miss " in
      *" $road "*)  # a known miss: passes only while exactly the 5 % fails (as TL_KNOWN_FAILURES)
        if [ $ok = 1 ] && [ $over = 1 ]; then echo "known $road seed $seed: $d m over the limit $limit m (a known miss), lock while active $l s"
        elif [ $ok = 1 ]; then echo "FAIL $road seed $seed: $d m now within $limit m: take $road out of known_miss"; fail=1
        else echo "FAIL $road seed $seed: $d m, lock while active $l s"; fail=1; fi;;
      *)
        if [ $ok = 1 ] && [ $over = 0 ]; then echo "ok   $road seed $seed: $d m, lock while active $l s"
        else echo "FAIL $road seed $seed: $d m (limit ${limit:-none}), lock while active $l s"; fail=1; fi;;
    esac
  done
done
r=$(run "$WORK/control" "$SRC/scenarios/hydraulic/sensors-car-snow-adaptive-smc.yaml" --set sensors.seed=1 \
    --set "controller=$(nohold "$(ctrl snow)")") || { echo "FAIL control run failed"; fail=1; r="0 0"; }
if awk -v l="${r#* }" 'BEGIN{exit !(l > 0)}'; then echo "ok   control (snow, seed 1, no hold): locks ${r#* } s"
else echo "FAIL control (snow, seed 1, no hold) does not lock: the check measures nothing"; fail=1; fi
exit $fail
