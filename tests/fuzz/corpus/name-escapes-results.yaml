name: ../../../ESCAPED
vehicle:
  model: quarter_car
  mass: 400
  wheel_inertia: 1.3
  wheel_radius: 0.3
  air_drag: 0.3
  rolling_resistance: {c1: 0.01, c2: 6.5e-6}
  wheel_viscous_friction: 0.0
tire:
  model: magic_formula
  B: 10
  C: 1.9
  D: 1.0
  E: 0.97
  mu0: 1.0
  similarity: linear
road:
  mu: [[0, 0.8], [2.0, 0.4], [2.8, 1.0]]
initial:
  speed: 24
driver:
  brake_torque: [[0, 0], [1.0, 0], [1.5, 2500], [4.0, 2500]]
controller:
  type: adaptive_smc
  slip_ref: 0.15
  K: 200
  lambda: 100
  smoothing: low_pass
  filter_cutoff: 30
  active: [1.1, 3.6]
  model_error: 0.25
  rate: 1000
sim:
  plant: bullet
  dt: 0.001
  duration: 4.0
  stop_speed: 0.1
expect:
  lock_time_active_s: {max: 0.0}
  slip_band_fraction: {min: 0.9}
