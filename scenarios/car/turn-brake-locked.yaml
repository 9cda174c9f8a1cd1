# Braking in a turn with ABS off: the locked wheels lose their side force and the car
# leaves the circle along its tangent, whatever the driver steers.
name: car-turn-brake-locked
description: "Braking in a turn: R = 100 m at 80 km/h, full pedal at 3 s, ABS off, driver follows the circle."
vehicle: {model: car, preset: sedan}
# tire: the preset's (scenarios/presets/tire/sedan.yaml: longitudinal peak 1.0 at s = 0.16,
# locked F(1) = 0.80 of the peak; lateral peak 1.0 at 8.9 degrees).
road: {mu: 1.0}
initial: {speed_kmh: 80}
driver:
  brake_pedal: [[0, 0], [3.0, 0], [3.2, 1.0]]
  steering: {mode: circle, radius: 100, direction: left}
controller: {type: none}
sim: {duration: 10, stop_speed: 0.5}
expect:
  # Locked, the tires slide at 0.8 mu g with no side force: the car runs along the tangent.
  # The 3 s on the circle cost at most 2.2 m/s (drag, rolling and cornering resistance
  # under 0.75 m/s^2), so it slides at least 20^2 / (2 x 8.2) = 24 m, and 24 m along the
  # tangent end sqrt(100^2 + 24^2) - 100 = 2.8 m off the circle: more than 2.5 m.
  path_deviation_m: {min: 2.5}
