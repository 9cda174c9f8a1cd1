# The paper's manoeuvre (scenarios/paper/elhadri-braking.yaml) as an ECU sees it:
# a 48-tooth ring timed edge to edge on a 1 us timer, an accelerometer with
# 0.05 m/s^2 rms noise and 0.02 m/s^2 bias, and the law fed the fused
# reference-speed estimate instead of the true v (docs/sensors.md).
name: sensors-paper-48-teeth
description: >
  Paper section 6 with real sensing: 48-tooth wheel-speed sensor (period measurement,
  1 us timer, dropout below 0.8 m/s), longitudinal accelerometer (0.05 m/s^2 rms,
  0.02 m/s^2 bias), fused reference-speed estimate; the adaptive SMC sees only these.
vehicle:
  model: quarter_car
  mass: 400
  wheel_inertia: 1.3
  wheel_radius: 0.3
  air_drag: 0.3
  rolling_resistance: {c1: 0.01, c2: 6.5e-6}
  wheel_viscous_friction: 0.0
tire: {model: magic_formula, B: 10, C: 1.9, D: 1.0, E: 0.97, mu0: 1.0, similarity: linear}
road:
  mu: [[0, 0.8], [2.0, 0.4], [2.8, 1.0]]
initial: {speed: 24}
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
sensors:
  seed: 1
  wheel: {teeth: 48, method: period, timer: 1.0e-6, min_speed: 0.8}
  accel: {noise: 0.05, bias: 0.02}
  estimator: {type: fusion}
sim: {plant: bullet, dt: 0.001, duration: 4.0, stop_speed: 0.1}
expect:
  # The law keeps the wheel rolling while active, whatever it is told about v.
  lock_time_active_s: {max: 0.0}
  # Issue 12: the reference speed within 3 % of the true speed above 5 km/h with 48-tooth
  # sensors and 0.05 m/s^2 of accelerometer noise: a speed error of 3 % is a slip error of
  # 0.03, the whole width of the slip band (metrics.slip_band) the law is asked to hold.
  vref_max_error: {max: 0.03}
