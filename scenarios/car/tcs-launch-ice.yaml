# TCS launch on ice: full throttle (2500 N m at the wheels) on mu 0.1 from 2 m/s, front-
# wheel drive; the traction law (s_d = -0.03 on the driven wheels, through their brakes)
# holds the slip instead of letting the wheels spin up.
name: car-tcs-launch-ice
description: "Full-throttle launch on ice (mu 0.1), FWD, TCS on the driven wheels."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 0.1}
initial: {speed: 2}
driver:
  throttle: [[0, 0], [0.2, 0], [0.4, 1.0]]
  steering: {mode: hold_heading}
# On ice the peak slip is 0.016 (Pacejka similarity: 0.164 x mu / mu0): s_d = -0.03.
controller: {type: adaptive_smc, slip_ref: -0.03}
sim: {duration: 6}
expect:
  # The driven wheels do not spin up: a spinning wheel reads s -> -1; held above -0.1
  # (the nominal curve's s = 1 on mu 0.1) a driven tire keeps >= 0.80 of its peak.
  min_slip: {min: -0.1}
  # Only the front axle (F_z <= 8175 N, acceleration moves load rearwards) pushes:
  # a <= 0.1 x 8175 / 1500 = 0.545 m/s^2, so in 5.6 s at most 2 + 3.05 = 5.1 m/s. Held
  # above -0.1: a >= 0.8 x 0.545 - 0.105 (rolling resistance 147 N, drag < 10 N)
  # = 0.33 m/s^2: >= 2 + 1.85 = 3.8 m/s.
  final_speed_mps: {min: 3.8, max: 5.1}
