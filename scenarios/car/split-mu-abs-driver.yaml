# Split-mu straight braking (left wheels on packed snow mu 0.2, right on dry mu 1.0),
# ABS on every wheel and a driver who holds the lane (closed-loop line, y = 0).
# Wheel-individual ABS leaves a large yaw moment (the braking forces differ by the
# friction difference); the rear axle is held at a lower slip, 0.04, to keep its
# cornering force (the usual ABS compromise for stability, cf. select-low on the rear
# axle). With the rear at 0.12 as well the rear slides out: measured heading change
# 0.34 rad and a drift of 0.9 m out of the lane (docs/vehicles.md).
name: car-split-mu-abs-driver
description: "Split-mu braking from 100 km/h, ABS on, closed-loop driver holding the lane."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road:
  mu: 1.0
  areas:
    - {split: {left: 0.2, right: 1.0, y: 0.0}, x: [-10, 400]}   # y > 0 (left of the centre line): 0.2
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]
  steering: {mode: line, y: 0.0}
controller: {type: adaptive_smc, slip_ref: 0.08, rear: {slip_ref: 0.04}, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
sim: {duration: 12, stop_speed: 0.5}
expect:
  # The car must stay in its 3.5 m lane (ECE R13-H's split-mu criterion): a 1.8 m wide
  # car centred at the start may drift (3.5 - 1.8) / 2 = 0.85 m.
  lateral_deviation_m: {max: 0.85}
  # Heading: the driver counter-steers the yaw moment of the unequal braking forces;
  # a heading error above 5 degrees (0.087 rad) would take the car out of that lane
  # within a second at the speeds of the stop.
  heading_change_rad: {max: 0.087}
  lock_time_active_s: {max: 0.0}
  # Slower than on uniform dry: the left wheels carry at most mu 0.2. Friction bound:
  # a <= (0.2 + 1.0) / 2 g + 0.3 -> s >= 27.78^2 / (2 x 6.19) = 62.3 m.
  stopping_distance_m: {min: 62.3}
