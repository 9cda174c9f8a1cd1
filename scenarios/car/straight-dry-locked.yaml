# Straight-line braking from 100 km/h on dry asphalt, ABS off: all four wheels lock.
name: car-straight-dry-locked
description: "Straight-line braking from 100 km/h on dry asphalt, ABS off: all four wheels lock."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]   # full pedal in 0.2 s (locks every wheel without ABS)
  steering: {mode: hold_heading}
controller: {type: none}
sim: {duration: 12, stop_speed: 0.5}
expect:
  # Locked: every tire slides at F(1) = 0.80 of its peak whatever its load, so the car
  # decelerates at 0.80 mu g + drag + rolling resistance (7.85 .. 8.2 m/s^2) once locked:
  # s between 27.78^2 / (2 x 8.2) = 47.1 m and 27.78^2 / (2 x 7.85) + 2.8 m (ramp) = 52.0 m,
  # clearly longer than the 38-42 m with ABS.
  stopping_distance_m: {min: 47.1, max: 52.0}
  # Locked from the end of the ramp to the stop: at least (27.78 - 0.5) / 8.2 - 0.3 = 3.0 s.
  wheel_lock_time_s: {min: 3.0}
  # MFDD, taken while fully locked: 0.80 mu g = 7.85 plus at most 0.35 of drag and rolling.
  mfdd_mps2: {min: 7.85, max: 8.2}
