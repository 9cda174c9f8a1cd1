# Friction rise while braking with ABS (ECE R13-H Annex 6 in spirit): packed snow (0.2)
# to dry (1.0) at x = 40 m. No lock, and the deceleration must recover on the dry part.
name: car-mu-low-to-high-abs
description: "Braking from 100 km/h, mu 0.2 -> 1.0 at x = 40 m, ABS on, driver holds the heading."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road:
  mu: 1.0
  mu_zones: [[-100, 0.2], [40, 1.0]]
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]
  steering: {mode: hold_heading}
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
metrics:
  window: [3.0, 4.0]   # s: on dry for sure (the car reaches x = 40 m within 2.5 s)
sim: {duration: 12, stop_speed: 0.5}
expect:
  lock_time_active_s: {max: 0.0}
  # Recovery: over a second on the dry part the ABS must reach the dry-road level: slip
  # in the band keeps F >= F(0.09) = 0.94 of the peak, so a >= 0.94 g = 9.2 m/s^2 (less
  # 0.2 for the lag of the law), and never above mu g + resistances = 10.2.
  window_decel_mps2: {min: 9.0, max: 10.2}
