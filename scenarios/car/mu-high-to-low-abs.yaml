# Friction drop while braking with ABS (ECE R13-H Annex 6 in spirit): dry (1.0) to
# packed snow (0.2) at x = 30 m. No wheel may lock after the jump.
name: car-mu-high-to-low-abs
description: "Braking from 100 km/h, mu 1.0 -> 0.2 at x = 30 m, ABS on, driver holds the heading."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road:
  mu: 1.0
  mu_zones: [[-100, 1.0], [30, 0.2]]    # along x: start m, mu
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]
  steering: {mode: hold_heading}
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
sim: {duration: 20, stop_speed: 0.5}
expect:
  lock_time_active_s: {max: 0.0}
  heading_change_rad: {max: 0.05}
  # Friction bound: 14 m of ramp and dry braking bring 27.8 m/s down at most to
  # sqrt(27.8^2 - 2 x 10.1 x 16) = 21.0 m/s at the jump; on snow the rest takes at least
  # 21.0^2 / (2 (0.2 g + 0.3)) = 96.9 m: s >= 30 - 14 + 96.9 = 112.9 m... conservatively 110 m.
  stopping_distance_m: {min: 110}
