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
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]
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
  # The sedan pitches 4.8e-3 rad per m/s^2 of deceleration (scenarios/sensors/car-wet-adaptive-smc.yaml).
  # Its pitch mode (1.35 Hz, damping 0.36), the coasting forces that do not pitch it and the
  # confirmation over 3 tire relaxation lengths (0.3 m): scenarios/sensors/car-wet-adaptive-smc.yaml.
  estimator: {type: fusion, pitch_gradient: 4.8e-3, pitch_frequency: 1.35, pitch_damping: 0.36, coast_rolling: 0.0553, coast_drag: 3.03e-4, confirm_travel: 0.3}
sim: {duration: 15, stop_speed: 0.5}
expect:
  # ECE R13-H's split-mu criterion: a 1.8 m wide car centred in its 3.5 m lane may drift 0.85 m.
  lateral_deviation_m: {max: 0.85}
  # A heading error above 5 degrees (0.087 rad) would take the car out of that lane within a second.
  heading_change_rad: {max: 0.087}
  # NOT MET with real sensing: a wheel locks while the law is active (docs/brakes.md, "Real
  # sensors and the modulator"). A known failure (issue 12): CTest passes this scenario only
  # while exactly this bound fails (TL_KNOWN_FAILURES in CMakeLists.txt), so a fix shows.
  lock_time_active_s: {max: 0.0}
  # Friction: a <= (0.2 + 1.0) / 2 g + 0.3 -> s >= 62.3 m. Upper: the ideal split stop
  # 27.78^2 / (2 x 0.6 g) = 65.6 m at ECE R13-H's utilisation 0.75, + 2.8 m ramp + 2.8 m build = 93.0 m.
  stopping_distance_m: {min: 62.3, max: 93.0}
