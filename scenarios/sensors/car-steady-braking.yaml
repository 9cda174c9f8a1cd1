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
  # 2 s rolling first (the ECU learns the accelerometer's offset), then 0.3 of the pedal:
  brake_pedal: [[0, 0], [2.0, 0], [2.2, 0.3]]   # 0.3 x (2 x 2500 + 2 x 1200) N m / 0.31 m = 7.2 kN, 0.49 g with drag
  steering: {mode: hold_heading}
controller: {type: none}
sensors:
  seed: 1
  wheel: {teeth: 48, method: period, timer: 1.0e-6, min_speed: 0.8}
  accel: {noise: 0.05, bias: 0.02}
  lateral: {noise: 0.05}
  yaw_rate: {noise: 0.002}
  # The sedan's pitch (docs/sensors.md, "The pitch model, derived"): the load transfer m h = 825 N m per
  # m/s^2 on the pitch stiffness 2 k (a^2 + b^2) = 2 x 23551 N/m x (1.2^2 + 1.5^2) m^2 = 1.738e5 N m/rad
  # (spring and tire in series) less the weight's moment m g h = 8093 N m/rad (the CG moves forward over
  # the ground as the body pitches): k_p = 825 / 1.657e5 = 4.98e-3 rad per m/s^2; on I_yy = 2400 kg m^2
  # sqrt(1.657e5 / 2400) = 8.31 rad/s, 1.32 Hz; the dampers 2 c (a^2 + b^2) = 14760 N m s/rad: damping
  # ratio 14760 / (2 sqrt(1.657e5 x 2400)) = 0.37. The suspension line pitches with the body: each spring
  # also takes H theta of the horizontal force H = F_z A / g through its joint, which stiffens the pitch by
  # 1 + k_p s A (A / g + e): s = k / k_spring = 23551 / 26000 = 0.906, e = (b - a) / (2 h) = 0.3 / 1.1 =
  # 0.273 (4.6 % at 0.9 g, 0.4 % at 0.2 g). The accelerometer's axis pitches too: a = (f_x + g sin theta) / cos theta.
  # Coasting forces that do not pitch it: drag at the centre of mass (c_air / m = 0.40 / 1500 = 2.67e-4 1/m),
  # and of the rolling resistance (c1 + c2 v^2) g, at the axle, the share r / h = 0.31 / 0.55 = 0.564:
  # 0.01 x 9.81 x 0.564 = 0.0553 m/s^2 and 2.67e-4 + 6.5e-6 x 9.81 x 0.564 = 3.03e-4 1/m.
  # A released tire's overshoot of the ground speed relaxes over a few relaxation lengths (the preset's
  # sigma = 0.1 m): a wheel above the estimate confirms it only after 3 sigma = 0.3 m of travel as well as 20 ms.
  # Rolling freely the fastest (rear) wheel carries its rolling resistance less its spin-down,
  # (0.01 + 6.5e-6 x 27.4^2) x 3220 N - 1.1 x 0.33 / 0.31^2 = 44.1 N on the slip stiffness 19 x 3220 N:
  # roll_slip 7.2e-4; the offset at the pedal is the least-squares slope over the last 1.5 s of the roll
  # (the first 0.5 s, where the simulated car settles, left out).
  estimator: {type: fusion, pitch_gradient: 4.98e-3, pitch_frequency: 1.32, pitch_damping: 0.37, pitch_spring_share: 0.906, pitch_load_balance: 0.273, pitch_tilt: true, coast_rolling: 0.0553, coast_drag: 3.03e-4, confirm_travel: 0.3, roll_slip: 7.2e-4, roll_fit: 1.5}
sim: {duration: 12, stop_speed: 0.5}
expect:
  # No stop beats the brake torque: 7.16 kN + drag and rolling resistance (< 0.5 kN)
  # decelerate 1500 kg at most 5.1 m/s^2; the pedal comes at 27.11 m/s (100 km/h less 2 s of
  # coasting): s >= 27.11^2 / (2 x 5.1) = 72.0 m.
  stopping_distance_m: {min: 72.0}
  # Issue 12's figure, 1 % above 5 km/h. No law regulates: once a wheel has held a steady
  # slip (w / v_ref within 0.5 % of its mean) for 0.3 s the estimate anchors to it
  # (docs/sensors.md). Constant brake torque is a constant tire force and so a constant
  # slip: w / v stays what it was at the anchoring, when the estimate was the accelerometer
  # integrated over 0.5 s from the pedal (an offset of <= 0.02 m/s^2: 0.01 m/s, 0.04 % of
  # 26 m/s); the anchor's loop learns the offset from the wheel. Before it: the offset
  # learned while rolling freely. The reading's age (up to 1.5 tooth periods, 33 ms at
  # 5 km/h) is brought to now with the deceleration.
  vref_max_error: {max: 0.01}
