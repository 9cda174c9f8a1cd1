# Straight-line braking from 100 km/h on dry asphalt (mu 1.0), ABS (adaptive SMC, s_d 0.12) on every wheel, in the spirit of ISO 21994.
name: car-straight-dry-abs
description: "Straight-line braking from 100 km/h on dry asphalt (mu 1.0), ABS (adaptive SMC, s_d 0.12) on every wheel, in the spirit of ISO 21994."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]   # full pedal in 0.2 s (locks every wheel without ABS)
  steering: {mode: hold_heading}
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
metrics:
  adhesion_utilisation: true   # ECE R13-H: z_AL with ABS against k_M from separate runs without ABS
sim: {duration: 12, stop_speed: 0.5}
expect:
  # Bounds from the friction: no stop is shorter than v0^2 / (2 (mu g + drag + rolling))
  # = 27.78^2 / (2 x 10.1) = 38.2 m (at least 0.1 m more for the 0.2 s pedal ramp);
  # real cars with good tires need 35-42 m, and slip held within 0.03 of 0.12 keeps
  # every tire at F(0.09) = 0.94 of its peak or better: <= 27.78^2 / (2 x 0.94 g) + 2.8 m
  # (the ramp at 27.8 m/s) = 44.6 m; we ask for the real-car bound 42 m.
  stopping_distance_m: {min: 38.2, max: 42.0}
  # No wheel may lock while its law is active (v* > 1 m/s).
  lock_time_active_s: {max: 0.0}
  # The driver holds the heading on a uniform road: nothing turns the car.
  heading_change_rad: {max: 0.02}
  slip_band_fraction: {min: 0.9}
  # ECE R13-H Annex 6 asks epsilon = z_AL / k_M >= 0.75. It cannot much exceed 1: k_M is
  # the best braking without a locked wheel; 1.05 allows for the bisection's resolution
  # and the regulation's fixed rolling-resistance terms (0.015 and 0.010).
  epsilon: {min: 0.75, max: 1.05}
