# TCS launch on split friction: left wheels on ice (0.1), right on dry (1.0), FWD with an
# open differential: without TCS the ice wheel spins; TCS brakes it.
name: car-tcs-launch-split-mu
description: "Full-throttle launch on split mu (left 0.1, right 1.0), FWD open differential, TCS through the brakes."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road:
  mu: 1.0
  areas:
    - {split: {left: 0.1, right: 1.0, y: 0.0}}
initial: {speed: 2}
driver:
  throttle: [[0, 0], [0.2, 0], [0.4, 0.5]]
  steering: {mode: line, y: 0.0}
controller: {type: adaptive_smc, slip_ref: -0.05}
sim: {duration: 5}
expect:
  # No driven wheel spins up (s -> -1 when it does).
  min_slip: {min: -0.3}
  # The open differential gives each front wheel 625 N m; the dry wheel carries it all
  # (2016 N at r = 0.31 m, within its 4000+ N of grip), the ice wheel at most
  # 0.1 x 4000 N: a <= (2016 + 400) / 1500 = 1.61 m/s^2; from 2 m/s in 4.6 s: <= 9.4 m/s.
  final_speed_mps: {max: 9.4}
  # The unequal drive forces turn the car toward the dry side; the driver holds its lane.
  path_deviation_m: {max: 0.85}
