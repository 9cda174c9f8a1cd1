# Straight-line braking from 100 km/h on dry asphalt, ABS off, with the MF 6.1 .tir
# tyre (scenarios/tires/MagicFormula61_Parameters.tir, a 255/55 R20 SUV tyre) on every
# wheel of the sedan: all four wheels lock and slide.
name: car-straight-dry-locked-tir
description: "The sedan's locked straight dry stop from 100 km/h with the MF 6.1 .tir tyre on every wheel."
vehicle: {model: car, preset: sedan}
tire:
  model: tir
  file: ../tires/MagicFormula61_Parameters.tir   # every wheel; loads 0.3 .. 0.75 FNOMIN
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver:
  brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]]   # full pedal in 0.2 s (locks every wheel without ABS)
  steering: {mode: hold_heading}
controller: {type: none}
sim: {duration: 12, stop_speed: 0.5}
expect:
  # Locked (kappa = -1): the file's sliding friction F(1)/F_z falls with the load
  # (PDX2 < 0): 0.908 at 2000 N (a rear wheel under full load transfer) to 0.838 at
  # 5000 N (a front one); the sedan's corner loads lie in 2000 .. 5000 N, so the car
  # decelerates at 0.838 .. 0.908 g = 8.22 .. 8.91 m/s^2 plus at most 0.35 of drag and
  # rolling resistance (as car/straight-dry-locked.yaml): 8.22 .. 9.26 m/s^2.
  # s between 27.78^2 / (2 x 9.26) = 41.7 m and 27.78^2 / (2 x 8.22) + 2.8 m (ramp) = 49.7 m.
  stopping_distance_m: {min: 41.7, max: 49.7}
  # Locked from the end of the ramp to the stop: at least (27.78 - 0.5) / 9.26 - 0.3 = 2.6 s.
  wheel_lock_time_s: {min: 2.6}
  # MFDD, taken while fully locked.
  mfdd_mps2: {min: 8.22, max: 9.26}
