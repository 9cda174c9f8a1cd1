// Plain snapshots of a run, the only thing the renderer sees: no Bullet types,
// no simulation state beyond what a frame shows. World frame ISO 8855: x forward
// along the road, y left, z up; SI units.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace tl::render {

struct WheelSnapshot {
  std::array<double, 3> position{};                 ///< wheel centre in the world, m
  std::array<double, 4> orientation{1, 0, 0, 0};    ///< wheel carrier (steer, no spin) quaternion w,x,y,z, world
  double spin_angle = 0.0;    ///< rotation about the wheel's axle (its +y), rad, positive rolling forward; unwrapped
  double radius = 0.3;        ///< m
  double width = 0.2;         ///< m
  double slip = 0.0;          ///< longitudinal slip, paper sign (positive braking), 1
  double slip_ref = 0.0;      ///< controller's slip reference, 1 (0 when none)
  double mu = 1.0;            ///< road friction under the wheel, 1
  double mu_est = 0.0;        ///< controller's friction estimate, 1 (0 when none)
  double brake_torque = 0.0;  ///< applied brake torque magnitude, N m (>= 0)
  double drive_torque = 0.0;  ///< applied drive torque, N m (positive forward)
  double fz = 0.0;            ///< normal load, N (>= 0)
  double fx = 0.0;            ///< tire force on the wheel along its heading, N (forward positive; braking < 0)
  double fy = 0.0;            ///< lateral tire force, wheel frame, N (left positive)
  double omega = 0.0;         ///< spin rate about the axle, rad/s, positive rolling forward (motion blur)
  double slip_angle = 0.0;    ///< rad (car; 0 for the quarter car): skid marks use sqrt(slip^2 + tan^2)
  double brake_demand = 0.0;  ///< brake torque the driver asks of this wheel, N m (>= 0): the brake lights
  bool abs_active = false;    ///< the controller is regulating braking slip now
  bool tcs_active = false;    ///< the controller is regulating traction slip now
};

struct VehicleSnapshot {
  std::string label;                                 ///< e.g. "ABS on", drawn in the view
  double t = 0.0;                                    ///< simulated time, s
  std::array<double, 3> chassis_position{};          ///< chassis centre of mass in the world, m
  std::array<double, 4> chassis_orientation{1, 0, 0, 0};  ///< quaternion w,x,y,z, world
  std::array<double, 3> chassis_size{2.0, 1.0, 0.6}; ///< body drawn: length, width, height, m (a car's height
                                                     ///< is from the road; a quarter car's box is centred here)
  double speed = 0.0;                                ///< forward speed, m/s
  std::vector<WheelSnapshot> wheels;                 ///< 1 (quarter car) or 4 (FL, FR, RL, RR)
};

/// One output frame: one view per run (one for `run`, two side by side for `compare`).
struct Frame {
  double t = 0.0;                        ///< simulated time, s
  std::vector<VehicleSnapshot> views;
};

/// Friction along the road, for colouring: piecewise constant in x.
struct FrictionZone {
  double x_begin = 0.0;  ///< m
  double x_end = 0.0;    ///< m
  double mu = 1.0;       ///< 1
  double y_min = -1e9;   ///< m, lateral extent (split-mu: one half of the road); default the whole width
  double y_max = 1e9;    ///< m
};

struct RoadDescription {
  double x_begin = -20.0;                ///< m
  double x_end = 200.0;                  ///< m
  double width = 7.0;                    ///< m, centred on y = 0
  std::vector<FrictionZone> zones;       ///< empty: uniform road of friction `mu`
  double mu = 1.0;                       ///< friction where no zone applies
  bool mu_varies_in_time = false;        ///< a time schedule: colour the road by the mu under the wheel instead
  std::vector<double> mu_levels;         ///< the frictions a time schedule takes (for the legend)
};

}  // namespace tl::render
