# Straight braking from 100 km/h on dry asphalt (mu 1.0) with the hydraulic modulator
# (docs/brakes.md), adaptive_smc on every wheel, real sensors (48 teeth, accelerometer 0.05 m/s^2 rms, fused speed estimate).
# Its torque-actuator twin: scenarios/car/straight-dry-abs.yaml with controller.type=adaptive_smc.
name: hydraulic-sensors-car-dry-adaptive-smc
description: "Braking from 100 km/h on dry asphalt (mu 1.0), adaptive_smc through the hydraulic modulator, 48-tooth sensors, fused speed estimate."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: peak 1.0 at s = 0.16, Pacejka similarity).
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver:
  # 2 s rolling first: the ECU learns the accelerometer's offset from the freely rolling wheels
  # (roll_fit below; with 0.5 s it learns the tires' settling slip instead, docs/sensors.md); full pedal in 0.2 s.
  brake_pedal: [[0, 0], [2.0, 0], [2.2, 1.0]]   # full pedal in 0.2 s (150 bar in the master cylinder)
  steering: {mode: hold_heading}
# smoothing: the law's boundary layer sat(x / 0.5 m/s) instead of its 30 Hz low-pass on sign(x)
# (docs/brakes.md, "The adaptive SMC through the modulator"): inside the layer the law is
# proportional, dx/dt = -(K / phi) x with K / phi = 400 1/s; the 3 ms valve delay plus up to
# one 1 ms tick (tau = 3.5-4 ms) put that loop at K tau / phi = 1.4-1.6 rad, at the first-order
# loop's delay margin pi/2 (a narrower layer is past that margin, a wider one slower to act;
# the rear's split-mu band s_d v = 0.04 x 27.8 = 1.1 m/s holds two layer widths).
# The paper's low-pass relay swings the request by 2 K I / r = 1400 N m, which the orifices
# (about 30 000 N m/s) need 50 ms for: a 14 Hz limit cycle (+11 % dry, +16 % wet against
# torque actuation).
# lambda_d and boundary_layer_travel (docs/controller.md, "Through a real signal chain"; issue 12):
# - boundary_layer_travel = 2 pi r / teeth = 2 pi 0.31 m / 48 = 0.0406 m: the ring's edge period
#   0.0406 m / v* (1.6 ms at 25 m/s, 20 ms at 2 m/s) adds to the loop's 3.5-4 ms, so the layer
#   grows by (2 K / pi) 0.0406 / v* = 5.2 m/s / v* to keep K tau / phi at the margin pi/2.
# - lambda_d = 3e-3 s^2, the lumped disturbance d_hat: the paper's model over-estimates the
#   driver's torque by 25 % (625 N m on a front wheel at full pedal), more than the sliding term
#   K I / r = 710 N m leaves over once the sensed slip falls to 0, where phi_hat (hence mu_hat
#   phi_hat) vanishes: without d_hat the law then asks for ~50 N m and the wheel rolls free for
#   seconds (wet: 111.8 m). Outside the layer d_hat adds (I / r) |x| / lambda_d = 280-3900 N m/s
#   of brake (|x| = s_d v* = 0.24-3.3 m/s); inside it the PI loop s^2 + (K / phi) s + 1 / lambda_d
#   has its slow root near (1 / lambda_d) / (K / phi): 0.8 1/s at 27.8 m/s (K / phi = 400 1/s),
#   5.7 1/s at 2 m/s (K / phi = 65 1/s), a decade below the layer's own rate: it leaves the margin.
# The low-speed keys (issue 12, docs/controller.md "Low-speed hold"): regressor_floor_at_reference,
# slip_ref_speed 3 m/s, adaptation_speed 8 m/s, boundary_layer_travel 0.12 m (3 x the ring's 0.0406 m,
# the previous pass's measured setting), and hold_speed / hold_fraction:
# - hold_speed = 5 m/s: below the wheel-tire mode (15-40 Hz at 2-5 m/s, docs/brakes.md) the law
#   needs 3 edges per period to see it; the 48-tooth ring gives one per 2 pi r / 48 = 0.0406 m, so
#   it stops seeing a 40 Hz mode where 0.0406 m / v > (1 / 40 Hz) / 3: v < 0.0406 x 40 x 3 = 4.9 m/s.
#   Below it the law (still active) holds the brake instead of modulating on the aliased slip.
# - hold_fraction = 0.85 of the mean brake it commanded over the last 0.1 s above 5 m/s (capped
#   at mu_hat F_z r): the mean sits at the reference slip, below the peak; 15 % covers the pitch's
#   load change and the law's ripple (measured: 0.9 locks a wheel on snow or mu-jump for 1 of 8
#   seeds at hold_speed 4-4.5 m/s, 0.85 at 4.5-5 m/s locks none of seeds 1-8 on the five roads).
# - hold_release_slip = 0.5: during the hold a sensed slip above 0.5 is a wheel running into lock
#   under a held brake the tire no longer carries (a load or a friction the learned mean did not
#   see), not the ring's aliasing: on wheels that do not lock the sensed slip stays below 0.16 in
#   the hold (2-5 m/s, the five roads, seeds 1-4, measured at every 1 ms step); 0.5 is three times
#   that and half way to a locked wheel. The brake is released until the slip is back below 0.5,
#   and the held level drops to 0.85 of itself (docs/controller.md, "Low-speed hold").
# brakes.hydraulic.active_build (docs/brakes.md, "Active build"): while the pedal ramps the law
# asks for more than the driver's pressure (u_b < 0 adds brake, as with the torque actuator it is
# compared with); an ESP unit's pump builds it, the path TCS uses. Without it the wheel can only
# follow the master cylinder's 0.2 s ramp (docs/sensors.md, "Where the dry stop loses its 1.94 m").
controller: {type: adaptive_smc, smoothing: boundary_layer, boundary_layer: 0.5, boundary_layer_travel: 0.12, lambda_d: 3.0e-3, regressor_floor_at_reference: true, slip_ref_speed: 3.0, adaptation_speed: 8.0, hold_speed: 5.0, hold_fraction: 0.85, hold_release_slip: 0.5, slip_ref: 0.12, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s
brakes: {actuator: hydraulic, hydraulic: {active_build: true}}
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
  lock_time_active_s: {max: 0.0}
  # A uniform road and a driver holding the heading: nothing turns the car (as the torque twin).
  heading_change_rad: {max: 0.02}
  # Issue 12's figure: v_ref within 3 % of the true speed above 5 km/h (a 3 % speed error is a slip
  # error of 0.03, the whole width of the slip band a law is asked to hold; docs/sensors.md, "Figures").
  # est5's estimator and the 2 s roll: 0.17-0.98 % over sensors.seed 1-8 (7.01 % at most before, wet). CTest sensors/seed_robustness asserts it for seeds 1-8.
  vref_max_error: {max: 0.03}
