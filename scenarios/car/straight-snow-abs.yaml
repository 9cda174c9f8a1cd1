# Straight-line braking from 100 km/h on packed snow (mu 0.2), ABS on every wheel.
name: car-straight-snow-abs
description: "Straight-line braking from 100 km/h on packed snow (mu 0.2), ABS on every wheel."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 0.2}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]   # full pedal in 0.2 s (locks every wheel without ABS)
  steering: {mode: hold_heading}
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
sim: {duration: 25, stop_speed: 0.5}
expect:
  # On mu 0.2 the peak slip is 0.033 under Pacejka's similarity; s_d = 0.12 is then deep
  # in the sliding range, F(0.6) = 0.91 of the peak (the band: >= 0.89). ABS still keeps
  # the wheels turning. s >= 27.78^2 / (2 (0.2 g + 0.3)) = 169.6 m;
  # s <= 27.78^2 / (2 x 0.89 x 0.2 g) + 2.8 m = 223.7 m.
  stopping_distance_m: {min: 169.6, max: 223.7}
  lock_time_active_s: {max: 0.0}
  heading_change_rad: {max: 0.02}
