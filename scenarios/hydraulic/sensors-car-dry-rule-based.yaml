# Straight braking from 100 km/h on dry asphalt (mu 1.0) with the hydraulic modulator
# (docs/brakes.md), rule_based on every wheel, real sensors (48 teeth, accelerometer 0.05 m/s^2 rms, fused speed estimate).
# Its torque-actuator twin: scenarios/car/straight-dry-abs.yaml with controller.type=rule_based.
# rule_based: decel_threshold (-a) 50 m/s^2 instead of the paper wheel's 30: the valves'
# stepped build (1 ms pulses of about 2 bar, 33 N m) shakes the sedan's lighter wheel past
# 30 m/s^2 and released it at a few bar (docs/brakes.md, "Results").
name: hydraulic-sensors-car-dry-rule-based
description: "Braking from 100 km/h on dry asphalt (mu 1.0), rule_based through the hydraulic modulator, 48-tooth sensors, fused speed estimate."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: peak 1.0 at s = 0.16, Pacejka similarity).
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver:
  # 2 s rolling first: the ECU learns the accelerometer's offset from the freely rolling wheels
  # (roll_fit below; with 0.5 s it learns the tires' settling slip instead, docs/sensors.md); full pedal in 0.2 s.
  brake_pedal: [[0, 0], [2.0, 0], [2.2, 1.0]]   # full pedal in 0.2 s (150 bar in the master cylinder)
  steering: {mode: hold_heading}
# Low-speed hold (docs/brakes.md, "The baselines through real sensing"): below hold_speed the
# law holds hold_fraction (0.85, the default: as adaptive_smc's, measured there) of the mean brake
# it applied over hold_window (0.5 s, the default: one limit cycle of the slowest cycle, the rear
# wheels' on snow, measured 0.45 s; over whole cycles the mean brake is the mean tire torque, at
# most the peak). hold_speed 8 m/s: measured, above the highest speed a cycle locked at without it
# (6.8 m/s, seeds 1-8, dry/wet/split-mu/mu-jump, today's and the 2 s-roll estimator setup) plus
# the wait for the wheel's next recovery; adaptive_smc's 3 x 40 Hz x 0.0406 m = 4.9 m/s is for a
# law that does not smooth the ring's reading (this one reads it through the 10 ms ECU filter).
# latch_hand_back: below min_speed the law stays off for the rest of the stop (production ABS).
controller: {type: rule_based, slip_ref: 0.12, decel_threshold: 50, min_speed: 2.0, hold_speed: 8, latch_hand_back: true}   # ABS hands back to the driver below 2 m/s
brakes: {actuator: hydraulic}
sensors:   # what the ECU sees (as scenarios/sensors/, docs/sensors.md)
  seed: 1
  # rule_based differentiates the wheel speed every tick: the ECU smooths the ring's reading
  # over about two edge periods (10 ms) first, as scenarios/sensors/car-dry-rule-based.yaml.
  wheel: {teeth: 48, method: period, timer: 1.0e-6, min_speed: 0.8, filter: 0.01}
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
sim: {duration: 12, stop_speed: 0.5}
expect:
  # The pedal comes at v_b = 27.10 m/s, x_b = 54.88 m: 2 s of coasting from 27.78 m/s,
  # (m + 4 I / r^2) dv/dt = -(0.40 v^2 + (0.01 + 6.5e-6 v^2) m g), m = 1500 kg, I = 1.1 kg m^2, r = 0.31 m
  # (the run: 27.106 m/s, 54.880 m). stopping_distance_m counts from there (x at the stop minus x_b, docs/metrics.md).
  # The modulator (defaults, docs/brakes.md): the wheel pressure follows the master cylinder
  # through the inlet orifice, at most 2 sqrt(150 bar) / k_in = 97 ms plus the 3 ms valve delay
  # behind it: at most 0.1 s x 27.1 m/s = 2.7 m more than the torque actuator's stop.
  # Friction bound: nothing stops shorter than v_b^2 / (2 (mu g + drag + rolling)) = 27.10^2 / (2 (9.81 + 0.3)) = 36.3 m
  # (drag and rolling <= 0.3 m/s^2 over the stop: 0.01 g + (0.40 / 1500 + 6.5e-6 g) v_b^2 / 2 = 0.22).
  # Upper: with real sensing an ABS must still not be worse than locking every wheel (the
  # preset's locked F(1) = 0.80 of the peak, as scenarios/sensors/; drag left out): v_b^2 / (2 x 0.80 x 1.0 g)
  # = 46.8 m, plus 0.1 s x v_b = 2.7 m of pedal ramp and 2.7 m of build = 52.21 m -> 52.3 m.
  stopping_distance_m: {min: 36.3, max: 52.3}
  # No wheel may lock while its law is active (v* > 2 m/s): what an ABS is for.
  # Met since the baselines' low-speed hold (the controller line above; docs/brakes.md, "The
  # baselines through real sensing"), no longer a known failure: seeds 1-8 lock 0 s while active.
  lock_time_active_s: {max: 0.0}
  # A uniform road and a driver holding the heading: nothing turns the car (as the torque twin).
  heading_change_rad: {max: 0.02}
  # Issue 12's figure: v_ref within 3 % of the true speed above 5 km/h (a 3 % speed error is a slip
  # error of 0.03, the whole width of the slip band a law is asked to hold; docs/sensors.md, "Figures").
  # est5's estimator and the 2 s roll: 0.19-0.81 % over sensors.seed 1-8 (7.01 % at most before, wet).
  vref_max_error: {max: 0.03}
