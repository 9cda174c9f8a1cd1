# Straight-line braking from 100 km/h on wet asphalt (mu 0.5), ABS on every wheel.
name: car-straight-wet-abs
description: "Straight-line braking from 100 km/h on wet asphalt (mu 0.5), ABS on every wheel."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 0.5}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]   # full pedal in 0.2 s (locks every wheel without ABS)
  steering: {mode: hold_heading}
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
metrics:
  adhesion_utilisation: true   # ECE R13-H: z_AL with ABS against k_M from separate runs without ABS
sim: {duration: 12, stop_speed: 0.5}
expect:
  # Pacejka similarity: on mu 0.5 the peak slip halves (0.08); s_d = 0.12 sits past the
  # peak where F(0.12 / 0.5 = 0.24) is 0.99 of it, and the band keeps F >= 0.96 of it.
  # s >= 27.78^2 / (2 (0.5 g + 0.3)) = 74.1 m; s <= 27.78^2 / (2 x 0.96 x 0.5 g) + 2.8 m = 84.7 m.
  stopping_distance_m: {min: 74.1, max: 84.7}
  lock_time_active_s: {max: 0.0}
  heading_change_rad: {max: 0.02}
  # ECE R13-H Annex 6 asks epsilon = z_AL / k_M >= 0.75. It cannot much exceed 1: k_M is
  # the best braking without a locked wheel; 1.05 allows for the bisection's resolution
  # and the regulation's fixed rolling-resistance terms (0.015 and 0.010).
  epsilon: {min: 0.75, max: 1.05}
