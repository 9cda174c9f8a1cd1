# Straight-line ABS stop from 100 km/h on mu 0.5 (wet), bang_bang on every wheel, as the
# ECU sees it: 48-tooth rings timed edge to edge (1 us timer, dropout below 0.8 m/s),
# accelerometers with 0.05 m/s^2 rms noise and 0.02 m/s^2 bias, a 2 ms computation
# delay, and the law fed the fused reference-speed estimate (docs/sensors.md).
name: sensors-car-wet-bang-bang
description: "100 km/h ABS stop on mu 0.5, bang_bang, 48-tooth sensors, accelerometer 0.05 m/s^2 rms, fused speed estimate, 2 ms ECU delay."
vehicle: {model: car, preset: sedan}
road: {mu: 0.5}
initial: {speed_kmh: 100}
driver:
  # 2 s rolling first: the ECU learns the accelerometer's offset from the freely rolling wheels
  # (with 0.5 s it learns the tires' settling slip instead, docs/sensors.md); full pedal in 0.2 s.
  brake_pedal: [[0, 0], [2.0, 0], [2.2, 1.0]]   # locks every wheel without ABS
  steering: {mode: hold_heading}
# hydraulic_lag 3 ms, the valves' switching time (docs/brakes.md: valve_delay, "a few ms"), not the
# Simulink example's 10 ms: with real sensing the ring's edge period and the ECU's 2 ms already add to
# the relay's loop delay, and a 10 ms lag on top released too late (wet: 96.4-96.6 m, seeds 1-4;
# with 3 ms 88.9-89.4 m; docs/brakes.md, "The baselines through real sensing").
controller: {type: bang_bang, slip_ref: 0.12, min_speed: 2.0, delay: 0.002, hydraulic_lag: 0.003}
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
sim: {duration: 16, stop_speed: 0.5}
expect:
  # The pedal comes at v_b = 27.11 m/s (100 km/h less 2 s of drag and rolling resistance).
  # No stop beats the friction: s >= 27.11^2 / (2 (0.5 g + 0.3)) = 27.11^2 / (2 x 5.205) = 70.6 m.
  # ABS with real sensing must not be worse than locking every wheel (the preset's
  # locked F(1) = 0.80 of the peak, drag left out): s <= 27.11^2 / (2 x 0.80 x 0.5 g) + 2.7 m (the ramp) = 96.4 m.
  # Met since the law's lag is the valves' 3 ms (above): 89.36 m, seeds 2-4 88.90-89.42 m with est5's estimator (with the
  # Simulink's 10 ms it was 96.63 m, a known failure of issue 12).
  stopping_distance_m: {min: 70.6, max: 96.4}
  # The driver holds the heading on a uniform road: nothing turns the car.
  heading_change_rad: {max: 0.02}
  # Issue 12's figure: v_ref within 3 % of the true speed above 5 km/h. A 3 % speed error is
  # a slip error of 0.03, the whole width of the slip band a law is asked to hold; the budget:
  # the offset fitted over the roll (to ~0.0015 m/s^2) over the stop, the pitch model's error
  # (~1 % of the pitch), plus the pitch rebound when the wheels lock at the laws' 2 m/s cut-off (docs/sensors.md, "Figures").
  vref_max_error: {max: 0.03}
