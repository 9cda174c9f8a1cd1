# Split-mu straight braking with locked wheels and the steering wheel held straight:
# the unequal braking forces turn the car toward the high-friction side (right, yaw < 0).
name: car-split-mu-locked-open-loop
description: "Split-mu braking from 100 km/h, ABS off, steering held at 0."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road:
  mu: 1.0
  areas:
    - {split: {left: 0.2, right: 1.0, y: 0.0}, x: [-10, 400]}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]
  steering: 0
controller: {type: none}
sim: {duration: 12, stop_speed: 0.5}
expect:
  # Locked wheels slide at 0.8 mu F_z: per side 0.8 x (1.0 - 0.2) x 7360 N = 4.7 kN more
  # on the right, a yaw moment of 4.7 kN x 0.775 m = 3.6 kN m on I_zz = 2600 kg m^2 that
  # no side force of a locked tire resists: the car turns right (negative heading) by
  # well over 0.2 rad (11 degrees) before it stops.
  final_heading_rad: {max: -0.2}
  peak_yaw_rate_radps: {min: 0.2}
