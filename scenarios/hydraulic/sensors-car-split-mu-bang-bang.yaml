# Split-mu braking from 100 km/h (left wheels on packed snow mu 0.2, right on dry mu 1.0)
# with the hydraulic modulator, bang_bang on every wheel (the rear at slip 0.04, as in
# scenarios/car/split-mu-abs-driver.yaml), a driver holding the lane, real sensors (48 teeth, accelerometer 0.05 m/s^2 rms, fused speed estimate).
name: hydraulic-sensors-car-split-mu-bang-bang
description: "Split-mu braking from 100 km/h, bang_bang through the hydraulic modulator, driver holding the lane, 48-tooth sensors, fused speed estimate."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: peak 1.0 at s = 0.16, Pacejka similarity).
road:
  mu: 1.0
  areas:
    - {split: {left: 0.2, right: 1.0, y: 0.0}, x: [-10, 400]}   # y > 0 (left of the centre line): 0.2
initial: {speed_kmh: 100}
driver:
  # 2 s rolling first: the ECU learns the accelerometer's offset from the freely rolling wheels
  # (roll_fit below; with 0.5 s it learns the tires' settling slip instead, docs/sensors.md); full pedal in 0.2 s.
  brake_pedal: [[0, 0], [2.0, 0], [2.2, 1.0]]
  steering: {mode: line, y: 0.0}
# Low-speed hold (docs/brakes.md, "The baselines through real sensing"): below hold_speed the
# law holds hold_fraction (0.85, the default: as adaptive_smc's, measured there) of the mean brake
# it applied over hold_window (0.5 s, the default: one limit cycle of the slowest cycle, the rear
# wheels' on snow, measured 0.45 s; over whole cycles the mean brake is the mean tire torque, at
# most the peak). hold_speed 9 m/s: measured, above the highest speed a cycle locked at without it
# (7.7 m/s, seeds 1-8, dry/wet/split-mu/mu-jump, today's and the 2 s-roll estimator setup) plus
# the wait for the wheel's next recovery (the relay's cycle on snow is 0.45 s).
# latch_hand_back: below min_speed the law stays off for the rest of the stop (production ABS).
controller: {type: bang_bang, slip_ref: 0.08, rear: {slip_ref: 0.04}, min_speed: 2.0, hold_speed: 9, latch_hand_back: true}
brakes: {actuator: hydraulic}
sensors:   # what the ECU sees (as scenarios/sensors/, docs/sensors.md)
  seed: 1
  wheel: {teeth: 48, method: period, timer: 1.0e-6, min_speed: 0.8}   # 48-tooth rings, timed edge to edge
  accel: {noise: 0.05, bias: 0.02}   # m/s^2 rms noise, bias
  lateral: {noise: 0.05}
  yaw_rate: {noise: 0.002}
  # The estimator set of scenarios/sensors/ (est5: every term from the sedan's parameters, the same
  # on every road; copied from scenarios/sensors/car-wet-adaptive-smc.yaml, docs/sensors.md "Every seed (est5)"):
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
sim: {duration: 15, stop_speed: 0.5}
expect:
  # The pedal comes at v_b = 27.10 m/s, x_b = 54.88 m: 2 s of coasting from 27.78 m/s,
  # (m + 4 I / r^2) dv/dt = -(0.40 v^2 + (0.01 + 6.5e-6 v^2) m g), m = 1500 kg, I = 1.1 kg m^2, r = 0.31 m
  # (the run: 27.106 m/s, 54.880 m). stopping_distance_m counts from there (x at the stop minus x_b, docs/metrics.md).
  # ECE R13-H's split-mu criterion: a 1.8 m wide car centred in its 3.5 m lane may drift 0.85 m.
  lateral_deviation_m: {max: 0.85}
  # A heading error above 5 degrees (0.087 rad) would take the car out of that lane within a second.
  heading_change_rad: {max: 0.087}
  # Met since the baselines' low-speed hold (the controller line above; docs/brakes.md, "The
  # baselines through real sensing"), no longer a known failure: seeds 1-8 lock 0 s while active.
  lock_time_active_s: {max: 0.0}
  # Friction: a <= (0.2 + 1.0) / 2 g + 0.3 -> s >= 27.10^2 / (2 x 6.186) = 59.36 -> 59.3 m. Upper: the ideal split stop
  # 27.10^2 / (2 x 0.6 g) = 62.39 m at ECE R13-H's utilisation 0.75 (83.18 m), + 2.7 m ramp + 2.7 m build = 88.60 -> 88.7 m.
  stopping_distance_m: {min: 59.3, max: 88.7}
