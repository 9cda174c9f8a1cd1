// Plants: the quarter car on Bullet (wheel and chassis rigid bodies) and the
// paper's eqs. (1)-(2) integrated directly (the reference). Both call the same
// force element (quarter_car.hpp) every physics tick, before they integrate.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tractionlab/scenario/road.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/tire/transient.hpp"

namespace tl {

/// Actuator torques for one wheel over the next physics step.
struct WheelActuation {
  double brake_torque = 0.0;  ///< friction brake capacity, N m (>= 0): holds the wheel or slips at this torque
  double drive_torque = 0.0;  ///< N m, positive forward
};

/// One wheel after a step.
struct WheelState {
  double omega = 0.0;            ///< spin rate about the axle, rad/s, positive rolling forward (ISO: about +y)
  double spin_angle = 0.0;       ///< integrated spin, rad, unwrapped
  double speed = 0.0;            ///< circumferential speed r w, m/s
  double ground_speed = 0.0;     ///< hub speed over ground along the wheel's heading, m/s (what the controller reads as v)
  double slip = 0.0;             ///< kinematic slip (v - r w) / max(|v|, |r w|, 0.01 m/s), paper sign, 1
  double transient_slip = 0.0;   ///< the tire's relaxed slip s_t, 1
  double fx = 0.0;               ///< tire force on the wheel at the patch, forward positive, N (last step)
  double fz = 0.0;               ///< normal load, N, up positive (last step)
  double mu = 0.0;               ///< road friction under the wheel, 1 (last step)
  double brake_torque = 0.0;     ///< brake torque that acted, N m, signed about +y (negative opposes forward roll)
  double rolling_resistance = 0.0;  ///< F_rr, N, positive opposing forward motion
  double fy = 0.0;               ///< lateral tire force on the wheel, wheel frame, left positive, N (car)
  double slip_angle = 0.0;       ///< alpha = -atan(v_cy / |v_cx|), rad (car; 0 for the quarter car)
  double steer = 0.0;            ///< road-wheel steer angle, rad, positive left (car)
  double suspension = 0.0;       ///< suspension compression from the design position, m, positive bump (car)
  double joint_drift = 0.0;      ///< distance of the hub from its suspension line, m (car; 0 for an ideal joint)
  std::array<double, 3> position{};  ///< hub centre in the world, m
  std::array<double, 4> orientation{1, 0, 0, 0};  ///< wheel carrier (steer, not spin), quaternion w,x,y,z, world
};

/// The whole plant after a step.
struct PlantState {
  double t = 0.0;   ///< s
  double x = 0.0;   ///< chassis centre of mass along the road (world x), m
  double y = 0.0;   ///< chassis centre of mass, world y (left), m
  double z = 0.0;   ///< chassis centre of mass height, m
  double v = 0.0;   ///< forward speed: chassis velocity along its heading, m/s
  double vy = 0.0;  ///< lateral speed along the chassis y axis, m/s, positive left
  double a = 0.0;   ///< forward acceleration over the last step (dv/dt), m/s^2
  double ax = 0.0;  ///< longitudinal acceleration in the chassis frame, m/s^2
  double ay = 0.0;  ///< lateral acceleration in the chassis frame, m/s^2, positive left
  double yaw = 0.0;       ///< heading, rad, positive left (about world z), unwrapped
  double yaw_rate = 0.0;  ///< rad/s, positive left
  double pitch = 0.0;     ///< rad, positive nose down (about chassis +y)
  double roll = 0.0;      ///< rad, positive right side down (about chassis +x)
  std::array<double, 4> orientation{1, 0, 0, 0};  ///< chassis quaternion w,x,y,z, world
  double air_drag = 0.0;  ///< F_air, N, positive opposing forward motion
  std::vector<WheelState> wheels;  ///< 1 (quarter car) or 4: front-left, front-right, rear-left, rear-right
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual const PlantState& state() const = 0;
  /// Advance by dt with these actuator torques (one per wheel) and the road-wheel
  /// steer angle (rad, positive left; ignored by the quarter car): sense, tire
  /// force element, apply, integrate.
  virtual void step(std::span<const WheelActuation> act, double steer, double dt) = 0;
  virtual std::string name() const = 0;
};

/// The plant of `sc`. It keeps references into `sc`: the scenario must outlive the plant.
std::unique_ptr<Plant> make_plant(const Scenario& sc);

}  // namespace tl
