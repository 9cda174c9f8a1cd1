# Split-mu straight braking with ABS and the steering wheel held straight: the wheels
# keep turning, so their side forces resist the yaw moment; less yaw than locked.
name: car-split-mu-abs-open-loop
description: "Split-mu braking from 100 km/h, ABS on, steering held at 0."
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
controller: {type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0}   # ABS hands back to the driver below 2 m/s (7 km/h), as production systems do
sim: {duration: 12, stop_speed: 0.5}
expect:
  # Still toward the high-friction side (right): the braking-force difference remains,
  # and with nobody steering against it the car spins (measured: several turns; a wheel
  # of a spinning car can lock, so no lock bound here).
  final_heading_rad: {max: 0.0}
