# Straight-line ABS stop from 100 km/h on mu 1.0 (dry), adaptive_smc on every wheel, as the
# ECU sees it: 48-tooth rings timed edge to edge (1 us timer, dropout below 0.8 m/s),
# accelerometers with 0.05 m/s^2 rms noise and 0.02 m/s^2 bias, a 2 ms computation
# delay, and the law fed the fused reference-speed estimate (docs/sensors.md).
name: sensors-car-dry-adaptive-smc
description: "100 km/h ABS stop on mu 1.0, adaptive_smc, 48-tooth sensors, accelerometer 0.05 m/s^2 rms, fused speed estimate, 2 ms ECU delay."
vehicle: {model: car, preset: sedan}
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver:
  # 2 s rolling first: the ECU learns the accelerometer's offset from the freely rolling wheels
  # (with 0.5 s it learns the tires' settling slip instead, docs/sensors.md); full pedal in 0.2 s.
  brake_pedal: [[0, 0], [2.0, 0], [2.2, 1.0]]   # locks every wheel without ABS
  steering: {mode: hold_heading}
# The low-speed keys (issue 12, docs/controller.md "Low-speed hold"; as scenarios/hydraulic/sensors-car-dry-
# adaptive-smc.yaml): the regressor at no less slip than s_d, s_d and the adaptation faded below 3 and 8 m/s,
# and below hold_speed = 5 m/s (the 48-tooth ring's 0.0406 m edge spacing gives fewer than 3 edges per period
# of a 40 Hz wheel-tire mode below 0.0406 x 40 x 3 = 4.9 m/s) the brake held at 0.85 of its mean over 0.1 s.
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0, delay: 0.002, regressor_floor_at_reference: true, slip_ref_speed: 3.0, adaptation_speed: 8.0, hold_speed: 5.0, hold_fraction: 0.85}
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
sim: {duration: 14, stop_speed: 0.5}
expect:
  # The pedal comes at v_b = 27.11 m/s (100 km/h less 2 s of drag and rolling resistance).
  # No stop beats the friction: s >= 27.11^2 / (2 (mu g + drag + rolling)) = 27.11^2 / (2 x 10.1) = 36.4 m.
  # ABS with real sensing must not be worse than locking every wheel (the preset's
  # locked F(1) = 0.80 of the peak, drag left out): s <= 27.11^2 / (2 x 0.80 x 1 g) + 2.7 m (the ramp) = 49.5 m.
  # Met since the low-speed keys above (seeds 1-8: 39.6-40.2 m, no wheel locked while the law is
  # active); before, the paper's law stopped in 47.5-53.2 m over seeds 1-8 (50.22 m with seed 1: 5 of 8
  # over this bound), about as good as locked wheels (a known failure until then, issue 12).
  stopping_distance_m: {min: 36.3, max: 49.6}
  # The driver holds the heading on a uniform road: nothing turns the car.
  heading_change_rad: {max: 0.02}
  # Issue 12's figure: v_ref within 3 % of the true speed above 5 km/h. A 3 % speed error is
  # a slip error of 0.03, the whole width of the slip band a law is asked to hold; the budget:
  # the offset fitted over the roll (to ~0.0015 m/s^2) over the stop, the pitch model's error
  # (~1 % of the pitch), plus the pitch rebound when the wheels lock at the laws' 2 m/s cut-off (docs/sensors.md, "Figures").
  vref_max_error: {max: 0.03}
