// The driver: what the scenario's driver section asks of each wheel at time t
// (brake and drive torque demands) and the road-wheel steer angle, open loop
// from schedules or closed loop from the vehicle state.
#pragma once

#include <vector>

#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"

namespace tl {

struct WheelDemand {
  double brake = 0.0;  ///< brake torque the driver's pedal asks of this wheel, N m (>= 0)
  double drive = 0.0;  ///< drive torque delivered to this wheel, N m, positive forward
};

struct DriverDemand {
  std::vector<WheelDemand> wheels;  ///< one per plant wheel
  double steer = 0.0;               ///< road-wheel steer angle, rad, positive left
  bool braking = false;             ///< the driver brakes (for the metrics: braking starts here)
};

class Driver {
 public:
  explicit Driver(const Scenario& sc);
  /// Demands at time t (s) for the plant state s (closed-loop modes read it).
  DriverDemand demand(double t, const PlantState& s, double dt);
  /// The same into d, reusing its storage (the simulation's per-step call: no allocation).
  void demand(double t, const PlantState& s, double dt, DriverDemand& d);
  /// Distance of the car's CG from the closed-loop path (line: y - y_ref; circle:
  /// distance from the centre - R, positive outside), m; NaN without a path.
  double path_error(const PlantState& s) const;

 private:
  enum class Steering { OpenLoop, HoldHeading, Line, Circle };
  const Scenario& sc_;
  int n_wheels_ = 1;
  double front_share_ = 0.0;  // share of the engine torque on the front axle
  Steering steering_ = Steering::OpenLoop;
  std::size_t brake_cursor_ = 0, drive_cursor_ = 0;  // the quarter car's schedule cursors
};

}  // namespace tl
