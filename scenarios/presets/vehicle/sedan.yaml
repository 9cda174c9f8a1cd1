# The `sedan` vehicle preset: a representative mid-size front-wheel-drive saloon
# (docs/vehicles.md gives where each number comes from). A scenario names it with
# `vehicle: {model: car, preset: sedan}`; its keys are the defaults, and any key
# of the scenario's `vehicle:` section overrides one of them. Without a `tire:`
# section the car gets the tire this file names.
vehicle:
  model: car
  mass: 1500                 # kg, whole car with wheels
  wheel_mass: 20             # kg, each wheel body
  wheel_inertia: 1.1         # kg m^2
  wheel_radius: 0.31         # m
  wheel_width: 0.205         # m (drawing only)
  air_drag: 0.40             # N s^2/m^2: c_x 0.30, frontal area 2.2 m^2, air 1.2 kg/m^3
  rolling_resistance: {c1: 0.01, c2: 6.5e-6, form: moment}   # the textbook moment, counted once
  wheel_viscous_friction: 0  # N m s
  max_brake_torque: 4000     # N m, any wheel's brake torque limit
  tire_vertical_stiffness: 2.5e5   # N/m
  cg_to_front: 1.2           # m
  wheelbase: 2.7             # m
  track_front: 1.55          # m
  track_rear: 1.55           # m
  cg_height: 0.55            # m
  inertia: {xx: 550, yy: 2400, zz: 2600}   # kg m^2, sprung body about its CG
  suspension:
    front: {stiffness: 26000, damping: 2000, travel_bump: 0.08, travel_rebound: 0.10, anti_roll: 0}
    rear: {stiffness: 26000, damping: 2000, travel_bump: 0.08, travel_rebound: 0.10, anti_roll: 0}
  brakes: {max_torque_front: 2500, max_torque_rear: 1200, lag: 0, rate_limit: 0}   # N m per wheel at full pedal
  driveline: {type: fwd, front_share: 0.5, engine_torque: 2500}   # N m to the driven wheels at full throttle
  steering_ratio: 16
  max_steer: 0.6             # rad
  body: {length: 4.6, width: 1.8, height: 1.4}   # m (drawing only)
  wheel_joint: lean
tire: {preset: sedan}
