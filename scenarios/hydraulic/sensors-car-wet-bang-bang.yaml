# Straight braking from 100 km/h on wet asphalt (mu 0.5) with the hydraulic modulator
# (docs/brakes.md), bang_bang on every wheel, real sensors (48 teeth, accelerometer 0.05 m/s^2 rms, fused speed estimate).
# Its torque-actuator twin: scenarios/car/straight-wet-abs.yaml with controller.type=bang_bang.
name: hydraulic-sensors-car-wet-bang-bang
description: "Braking from 100 km/h on wet asphalt (mu 0.5), bang_bang through the hydraulic modulator, 48-tooth sensors, fused speed estimate."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: peak 1.0 at s = 0.16, Pacejka similarity).
road: {mu: 0.5}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]   # full pedal in 0.2 s (150 bar in the master cylinder)
  steering: {mode: hold_heading}
# Low-speed hold (docs/brakes.md, "The baselines through real sensing"): below hold_speed the
# law holds hold_fraction (0.85, the default: as adaptive_smc's, measured there) of the mean brake
# it applied over hold_window (0.5 s, the default: one limit cycle of the slowest cycle, the rear
# wheels' on snow, measured 0.45 s; over whole cycles the mean brake is the mean tire torque, at
# most the peak). hold_speed 9 m/s: measured, above the highest speed a cycle locked at without it
# (7.7 m/s, seeds 1-8, dry/wet/split-mu/mu-jump, today's and the 2 s-roll estimator setup) plus
# the wait for the wheel's next recovery (the relay's cycle on snow is 0.45 s).
# latch_hand_back: below min_speed the law stays off for the rest of the stop (production ABS).
controller: {type: bang_bang, slip_ref: 0.12, min_speed: 2.0, hold_speed: 9, latch_hand_back: true}   # ABS hands back to the driver below 2 m/s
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
  # The modulator (defaults, docs/brakes.md): the wheel pressure follows the master cylinder
  # through the inlet orifice, at most 2 sqrt(150 bar) / k_in = 97 ms plus the 3 ms valve delay
  # behind it: at most 0.1 s x 27.8 m/s = 2.8 m more than the torque actuator's stop.
  # Friction bound: nothing stops shorter than v0^2 / (2 (mu g + drag + rolling)) = 74.1 m.
  # Upper: with real sensing an ABS must still not be worse than locking every wheel (the
  # preset's locked F(1) = 0.80 of the peak, as scenarios/sensors/): v0^2 / (2 x 0.80 x 0.5 g)
  # = 98.3 m, plus 2.8 m of pedal ramp and 2.8 m of build = 103.9 m.
  stopping_distance_m: {min: 74.1, max: 103.9}
  # No wheel may lock while its law is active (v* > 2 m/s): what an ABS is for.
  # NOT MET with real sensing: a wheel locks while the law is active (docs/brakes.md, "Real
  # sensors and the modulator"). A known failure (issue 12): CTest passes this scenario only
  # while exactly this bound fails (TL_KNOWN_FAILURES in CMakeLists.txt), so a fix shows.
  lock_time_active_s: {max: 0.0}
  # A uniform road and a driver holding the heading: nothing turns the car (as the torque twin).
  heading_change_rad: {max: 0.02}
