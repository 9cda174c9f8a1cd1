# Straight-line ABS stop from 100 km/h on mu 0.5 (wet), adaptive_smc on every wheel, as the
# ECU sees it: 48-tooth rings timed edge to edge (1 us timer, dropout below 0.8 m/s),
# accelerometers with 0.05 m/s^2 rms noise and 0.02 m/s^2 bias, a 2 ms computation
# delay, and the law fed the fused reference-speed estimate (docs/sensors.md).
name: sensors-car-wet-adaptive-smc
description: "100 km/h ABS stop on mu 0.5, adaptive_smc, 48-tooth sensors, accelerometer 0.05 m/s^2 rms, fused speed estimate, 2 ms ECU delay."
vehicle: {model: car, preset: sedan}
road: {mu: 0.5}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]   # full pedal in 0.2 s (locks every wheel without ABS)
  steering: {mode: hold_heading}
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0, delay: 0.002}
sensors:
  seed: 1
  wheel: {teeth: 48, method: period, timer: 1.0e-6, min_speed: 0.8}
  accel: {noise: 0.05, bias: 0.02}
  lateral: {noise: 0.05}
  yaw_rate: {noise: 0.002}
  # The sedan pitches 4.8e-3 rad per m/s^2 of deceleration: load transfer m h / L = 305.6 N
  # per m/s^2 an axle, 152.8 N a wheel, on the spring and the tire in series (23551 N/m):
  # 6.49 mm a wheel, front down and rear up, over L = 2.7 m. The ECU knows it (a vehicle
  # parameter), else it reads g sin(pitch) = 0.46 m/s^2 of phantom deceleration at 1 g.
  estimator: {type: fusion, pitch_gradient: 4.8e-3}
sim: {duration: 14, stop_speed: 0.5}
expect:
  # No stop beats the friction: s >= 27.78^2 / (2 (0.5 g + 0.3)) = 74.1 m.
  # ABS with real sensing must not be worse than locking every wheel (the preset's
  # locked F(1) = 0.80 of the peak): s <= 27.78^2 / (2 x 0.80 x 0.5 g) + 2.8 m = 101.1 m.
  # NOT MET with real sensing: the adaptive SMC stops in 104.7 m (98.2 m without the 2 ms
  # ECU delay), longer than the locked-wheel bound 101.1 m (docs/sensors.md, "Figures").
  # A known failure (issue 12): CTest passes this scenario only while exactly this bound
  # fails (TL_KNOWN_FAILURES in CMakeLists.txt), so a fix shows as a failing test.
  stopping_distance_m: {min: 74.1, max: 101.1}
  # The driver holds the heading on a uniform road: nothing turns the car.
  heading_change_rad: {max: 0.02}
