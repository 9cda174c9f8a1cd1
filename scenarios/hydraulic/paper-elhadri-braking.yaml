# The paper's manoeuvre (scenarios/paper/elhadri-braking.yaml) with the hydraulic modulator
# (brakes.actuator: hydraulic, docs/brakes.md): the law's torque is requested from the inner
# pressure loop; brake gain 5000 N m / 150 bar = 33.3 N m/bar, the driver's 2500 N m = 75 bar.
# El Hadri, Cadiou, M'Sirdi, "Adaptive sliding mode control of vehicle traction",
# section 6: one wheel carrying 400 kg braked from 24 m/s with a driver torque that
# would lock it; the adaptive sliding-mode law holds 15 % slip from 1.1 s to 3.6 s
# while the road friction changes.
name: hydraulic-elhadri-braking
description: >
  Paper section 6. One-wheel model, Magic Formula tire (B, C, D, E = 10, 1.9, 1, 0.97),
  driver brake torque rising to 2500 N m (Fig. 1), law (19) with K = 200, lambda = 100,
  s_d = 0.15, every controller parameter off by 25 %, active from 1.1 s to 3.6 s;
  the friction drops from 0.8 to 0.4 and then rises to 1.0 during braking (in the
  spirit of Fig. 5, within 0.2 .. 1).
vehicle:
  model: quarter_car
  mass: 400                 # kg (paper Table 1)
  wheel_inertia: 1.3        # kg m^2
  wheel_radius: 0.3         # m
  air_drag: 0.3             # N s^2/m^2
  rolling_resistance: {c1: 0.01, c2: 6.5e-6}   # not given in the paper: a passenger-car tire
  wheel_viscous_friction: 0.0
tire:
  model: magic_formula
  B: 10
  C: 1.9
  D: 1.0
  E: 0.97
  mu0: 1.0
  similarity: linear
road:
  mu: [[0, 0.8], [2.0, 0.4], [2.8, 1.0]]   # t s, mu; piecewise constant
initial:
  speed: 24                 # m/s
driver:
  brake_torque: [[0, 0], [1.0, 0], [1.5, 2500], [4.0, 2500]]   # N m (Fig. 1)
controller:
  type: adaptive_smc
  slip_ref: 0.15
  K: 200
  lambda: 100
  smoothing: low_pass
  filter_cutoff: 30         # Hz
  active: [1.1, 3.6]        # s
  model_error: 0.25
  rate: 1000                # Hz
brakes: {actuator: hydraulic}
sim:
  plant: bullet
  dt: 0.001
  duration: 4.0
  stop_speed: 0.1
expect:
  # The law must keep the wheel rolling while it is active, through the modulator too.
  lock_time_active_s: {max: 0.0}
  # An ABS must brake harder than a locked wheel: locked from the full demand at 1.5 s, the tire
  # gives F(1) = 0.915 of the peak (B, C, D, E = 10, 1.9, 1, 0.97), so the wheel alone takes
  # 9.81 x 0.915 x (0.8 x 0.5 + 0.4 x 0.8 + 1.0 x 1.2) = 17.2 m/s off the 24 m/s by 4 s: v(4 s) <= 6.8.
  final_speed_mps: {max: 6.8}
