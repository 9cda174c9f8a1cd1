# Steady braking without ABS intervention (pedal 0.3, about 0.45 g: no wheel near its
# peak slip) from 100 km/h on dry asphalt, the ECU estimating the speed from 48-tooth
# rings fused with the accelerometer (0.05 m/s^2 rms, 0.02 m/s^2 bias). Issue 12's
# figure: the estimate within 1 % of the true speed above 5 km/h (docs/sensors.md).
name: sensors-car-steady-braking
description: "Steady 0.45 g braking from 100 km/h, no ABS intervention, the reference speed estimated from 48-tooth sensors and the accelerometer."
vehicle: {model: car, preset: sedan}
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 0.3]]   # 0.3 x (2 x 2500 + 2 x 1200) N m / 0.31 m = 7.2 kN, 0.49 g with drag
  steering: {mode: hold_heading}
controller: {type: none}
sensors:
  seed: 1
  wheel: {teeth: 48, method: period, timer: 1.0e-6, min_speed: 0.8}
  accel: {noise: 0.05, bias: 0.02}
  lateral: {noise: 0.05}
  yaw_rate: {noise: 0.002}
  # The sedan's pitch per m/s^2 of deceleration (docs/sensors.md): 4.8e-3 rad.
  estimator: {type: fusion, pitch_gradient: 4.8e-3}
sim: {duration: 10, stop_speed: 0.5}
expect:
  # No stop beats the brake torque: 7.16 kN + drag and rolling resistance (< 0.5 kN)
  # decelerate 1500 kg at most 5.1 m/s^2: s >= 27.78^2 / (2 x 5.1) = 75.7 m.
  stopping_distance_m: {min: 75.7}
  # While braking the estimate is the accelerometer integrated (the wheels only raise it):
  # an offset it has not learned in the 0.5 s before braking, at most the 0.02 m/s^2 bias,
  # over the 6 s of braking gives 0.12 m/s; the noise's random walk 3 x 0.05 sqrt(1 ms x 6 s)
  # = 0.012 m/s; the 1 us timer on periods of >= 0.6 ms at most 0.2 % of a wheel speed the
  # estimate only rises to. Issue 12 asks 1 % relative (0.014 m/s at 5 km/h): NOT MET.
  vref_max_error_mps: {max: 0.15}
