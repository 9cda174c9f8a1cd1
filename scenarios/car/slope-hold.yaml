# A car braked to rest on a 10 % slope stays there: the low-speed tire treatment holds in
# both directions (the tires hold the slope force m g sin(5.7 deg) = 1464 N at rest).
name: car-slope-hold
description: "Braking to rest while climbing a 10 % grade from 5 m/s; brake held 3 s after the stop."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 1.0, grade: 0.10}
initial: {speed: 5}
driver:
  brake_pedal: [[0, 0], [0.2, 0], [0.4, 0.6]]
  steering: {mode: hold_heading}
controller: {type: none}
metrics:
  # After the stop the body rocks on its suspension (pitch at about 1.3 Hz with damping
  # ratio 0.3: e-fold decay in 0.4 s, from 0.2 m/s to 1 mm/s in about 2 s). The at-rest
  # metrics start 2.5 s after the stop.
  rest_settle: 2.5
sim: {duration: 12, stop_speed: 0.05, run_after_stop: 5.0}
expect:
  # Held: the patch springs carry the slope force, and in the 2.5 s that follow the car
  # moves less than 1 mm and slower than 1 mm/s, with no sign-flipping of F_x.
  rest_creep_m: {max: 0.001}
  rest_max_speed_mps: {max: 0.001}
  rest_fx_sign_changes: {max: 1}
