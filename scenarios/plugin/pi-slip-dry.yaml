# A user's controller as a plugin (software in the loop, docs/plugins.md): the plain C
# PI slip law of controllers/examples/pi_slip/pi_slip.c, built by CMake into
# BUILD/src/plugins/ and found by its bare name (library: pi_slip). The paper's quarter
# car and tire on dry asphalt (mu 0.9), a driver torque (3000 N m) that would lock the
# wheel (r mu F_z = 0.3 x 0.9 x 3924 N = 1059 N m), no air drag or rolling resistance
# so that the stop has a closed form.
name: plugin-pi-slip-dry
description: >
  PI slip controller from a C plugin (pi_slip), quarter car, Magic Formula
  (B, C, D, E = 10, 1.9, 1, 0.97: peak at s = 0.18, F(0.15) = 0.9968, F(1) = 0.9145),
  mu 0.9, braked from 25 m/s with 3000 N m reached in 50 ms.
vehicle:
  model: quarter_car
  mass: 400                 # kg
  wheel_inertia: 1.3        # kg m^2
  wheel_radius: 0.3         # m
  air_drag: 0.0
  rolling_resistance: {c1: 0.0, c2: 0.0}
tire: {model: magic_formula, B: 10, C: 1.9, D: 1.0, E: 0.97, mu0: 1.0, similarity: linear}
road: {mu: 0.9}
initial: {speed: 25}        # m/s
driver:
  brake_torque: [[0, 0], [0.05, 3000]]   # N m
controller:
  type: plugin
  library: pi_slip          # BUILD/src/plugins/libpi_slip.so (or TRACTIONLAB_PLUGIN_PATH; docs/plugins.md)
  params: {slip_ref: 0.15, omega: 40, zeta: 0.9, arm: 0.5, min_speed: 1.0}
  rate: 1000                # Hz
sim: {plant: bullet, dt: 0.001, duration: 6, stop_speed: 0.1}
expect:
  # The law regulates the whole stop above 1 m/s: the wheel never locks while it is active.
  lock_time_active_s: {max: 0.0}
  # It holds slip near its reference on dry: |s - 0.15| <= 0.03 for 90 % of the regulated
  # time after 0.2 s of settling (a PI with its poles at 40 rad/s settles in ~0.1 s).
  slip_band_fraction: {min: 0.9}
  # No tire beats its peak: the stop at the peak friction, v0^2 / (2 mu g) = 625 / 17.658
  # = 35.39 m, is the shortest possible (no drag, no rolling resistance here).
  # Held at s = 0.15 the tire gives 0.9968 of its peak: 35.51 m; the 50 ms ramp costs at
  # most 25 m/s x 50 ms / 2 = 0.63 m; 2 % of the stop (0.7 m) for the settling. The
  # locked wheel (F(1) = 0.9145) would stop in 38.70 m: the bound tells them apart.
  stopping_distance_m: {min: 35.39, max: 36.85}
