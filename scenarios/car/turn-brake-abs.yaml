# Braking in a turn (in the spirit of ISO 7975): steady circle of 100 m radius at
# 80 km/h (lateral acceleration 4.9 m/s^2, half the grip) with a closed-loop driver
# following the circle, then full pedal at 3 s with ABS on every wheel.
name: car-turn-brake-abs
description: "Braking in a turn: R = 100 m at 80 km/h on dry road, full pedal at 3 s, ABS on, driver follows the circle."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 1.0}
initial: {speed_kmh: 80}
driver:
  brake_pedal: [[0, 0], [3.0, 0], [3.2, 1.0]]
  steering: {mode: circle, radius: 100, direction: left}
controller: {type: adaptive_smc, slip_ref: 0.08, rear: {slip_ref: 0.04}, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
sim: {duration: 10, stop_speed: 0.5}
expect:
  # ABS keeps every wheel rolling, so the tires keep side force and the driver keeps the
  # car on its circle: within half a lane (3.5 m lane, 1.8 m car: 0.85 m) of the path.
  path_deviation_m: {max: 0.85}
  lock_time_active_s: {max: 0.0}
  # Friction bound: braking and cornering share mu g, so the mean deceleration of the
  # stop cannot exceed mu g plus drag and rolling resistance, 9.81 + 0.3.
  mean_decel_mps2: {max: 10.1}
