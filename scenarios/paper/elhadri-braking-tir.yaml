# The paper's braking manoeuvre (elhadri-braking.yaml) with a real tyre: the Magic
# Formula 6.1 .tir file of a 255/55 R20 SUV tyre (scenarios/tires/) on the quarter car.
# The mass is chosen so that the static load is FNOMIN: 688 kg x 9.81 = 6749 N (load
# ratio 0.9996). The brake torque is scaled with the lock torque mu_x F_z r
# (1.095 x 6749 x 0.38 = 2808 N m; the paper's 2500 N m is 2.1 times its 1177 N m).
name: elhadri-braking-tir
description: >
  Paper section 6 with the MF 6.1 tyre of scenarios/tires/MagicFormula61_Parameters.tir
  at F_z = FNOMIN: the adaptive sliding-mode law (K = 436, the paper's 200 scaled by M r;
  lambda = 100, s_d = 0.15,
  model error 25 %, its tire curve the B, C, D, E fit of the file at the static load)
  from 1.1 s to 3.6 s while the friction drops from 0.8 to 0.4 and rises to 1.0.
vehicle:
  model: quarter_car
  mass: 688                 # kg: F_z = M g = 6749 N = FNOMIN (6752 N)
  wheel_inertia: 1.5        # kg m^2: a 20-inch wheel with its tyre
  wheel_radius: 0.38        # m: effective rolling radius of the 0.3943 m tyre under FNOMIN
  air_drag: 0.3             # N s^2/m^2
  rolling_resistance: {c1: 0.01, c2: 6.5e-6}
  wheel_viscous_friction: 0.0
  max_brake_torque: 6000    # N m
tire:
  model: tir
  file: ../tires/MagicFormula61_Parameters.tir
  road_friction: scaling    # LMUX x mu / mu0 (the MF's own way)
  mu0: 1.0
road:
  mu: [[0, 0.8], [2.0, 0.4], [2.8, 1.0]]   # t s, mu; piecewise constant
initial:
  speed: 24                 # m/s
driver:
  brake_torque: [[0, 0], [1.0, 0], [1.5, 6000], [4.0, 6000]]   # N m: 2.1 x the lock torque, as the paper's
controller:
  type: adaptive_smc
  slip_ref: 0.15
  K: 436                    # the paper's 200 N m scaled as the torques are, by M r: 200 x (688 x 0.38) / (400 x 0.3)
  lambda: 100
  smoothing: low_pass
  filter_cutoff: 30         # Hz
  active: [1.1, 3.6]        # s
  model_error: 0.25
  rate: 1000                # Hz
sim:
  plant: bullet
  dt: 0.001
  duration: 4.0
  stop_speed: 0.1
metrics:
  window: [1.3, 3.6]        # s: the active window after 0.2 s of settling
expect:
  # The law must keep the wheel rolling while it is active: any lock is a failure.
  lock_time_active_s: {max: 0.0}
  # The paper's claim (Fig. 4), as for the B, C, D, E tire: within 0.03 of 15 % for 90 %
  # of the active window after 0.2 s of settling.
  slip_band_fraction: {min: 0.9}
  # No tire force beyond the peak: the file's peak mu_x at 6749 N with LMUX x mu is
  # 0.876, 0.438, 1.095 on mu 0.8, 0.4, 1.0, time-weighted over the window
  # (0.7, 0.8, 0.8 s) 0.800 g = 7.84 m/s^2, plus drag 0.3 x 24^2 / 688 = 0.25 and the
  # paper's twice-counted rolling resistance 2 x 0.0138 g = 0.27: at most 8.4.
  # In the band (s <= 0.18, past the peak) F >= F(0.18) = 0.819, 0.363, 1.056 mu-weighted
  # 0.743 g = 7.29; 90 % of the window there and the rest counted as nothing: >= 6.5.
  window_decel_mps2: {min: 6.5, max: 8.4}
