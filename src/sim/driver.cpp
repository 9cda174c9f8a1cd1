#include "tractionlab/sim/driver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tl {
namespace {

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

Driver::Driver(const Scenario& sc) : sc_(sc), n_wheels_(sc.car() ? 4 : 1) {
  const CarSpec& car = sc.vehicle.car;
  if (car.driveline == Driveline::Fwd) front_share_ = 1.0;
  else if (car.driveline == Driveline::Awd) front_share_ = car.awd_front_share;
  const SteeringMode m = sc.driver.steering_mode;
  steering_ = m == SteeringMode::HoldHeading ? Steering::HoldHeading
              : m == SteeringMode::Line      ? Steering::Line
              : m == SteeringMode::Circle    ? Steering::Circle
                                             : Steering::OpenLoop;
}

double Driver::path_error(const PlantState& s) const {
  const DriverSpec& dr = sc_.driver;
  if (n_wheels_ == 1) return std::nan("");
  if (steering_ == Steering::Line) return s.y - dr.line_y;
  if (steering_ == Steering::Circle) {
    const double side = dr.circle_left ? 1.0 : -1.0;
    return std::hypot(s.x, s.y - side * dr.circle_radius) - dr.circle_radius;
  }
  return std::nan("");
}

DriverDemand Driver::demand(double t, const PlantState& s, double dt) {
  DriverDemand d;
  demand(t, s, dt, d);
  return d;
}

// Flattened: the schedules inline (read every step).
[[gnu::flatten]] void Driver::demand(double t, const PlantState& s, double /*dt*/, DriverDemand& d) {
  if (d.wheels.size() != static_cast<std::size_t>(n_wheels_)) d.wheels.resize(static_cast<std::size_t>(n_wheels_));
  d.steer = 0.0;
  const DriverSpec& dr = sc_.driver;
  if (n_wheels_ == 1) {
    // Quarter car: the schedules are the wheel's torques.
    d.wheels[0].brake = dr.brake_torque(t, brake_cursor_);
    d.wheels[0].drive = dr.drive_torque(t, drive_cursor_);
    d.braking = d.wheels[0].brake > 0.0;
    return;
  }
  const CarSpec& car = sc_.vehicle.car;
  // Brake system: the pedal (0..1) scales each wheel's full-pedal torque.
  const double pedal = std::clamp(dr.brake_pedal(t), 0.0, 1.0);
  for (int i = 0; i < 4; ++i) d.wheels[static_cast<std::size_t>(i)].brake = pedal * (i < 2 ? car.brake_max_front : car.brake_max_rear);
  d.braking = pedal > 0.0;
  // Driveline: engine torque (throttle times the curve over speed) through ideal
  // open differentials, equal torque to both wheels of a driven axle.
  const double throttle = std::clamp(dr.throttle(t), 0.0, 1.0);
  const double te = throttle * car.engine_torque(std::max(0.0, s.v));
  const double front = front_share_;
  for (int i = 0; i < 4; ++i) d.wheels[static_cast<std::size_t>(i)].drive = 0.5 * te * (i < 2 ? front : 1.0 - front);
  // Steering.
  double delta = 0.0;
  const double v = std::max(std::abs(s.v), 1.0);
  const double L = car.wheelbase;
  if (steering_ == Steering::OpenLoop) {
    delta = dr.steering(t) * std::numbers::pi / 180.0 / car.steering_ratio;
  } else if (steering_ == Steering::HoldHeading) {
    delta = dr.gain_heading * wrap(0.0 - s.yaw) - dr.gain_yaw_rate * s.yaw_rate;
  } else if (steering_ == Steering::Line) {
    delta = dr.gain_heading * wrap(0.0 - s.yaw) + std::atan(dr.gain_lateral * (dr.line_y - s.y) / v) -
            dr.gain_yaw_rate * s.yaw_rate;
  } else {  // circle through the origin, heading +x at the start, centre at (0, +-R)
    const double R = dr.circle_radius;
    const double side = dr.circle_left ? 1.0 : -1.0;
    const double dx = s.x, dy = s.y - side * R;
    const double rho = std::hypot(dx, dy);
    const double path_heading = std::atan2(dy, dx) + side * std::numbers::pi / 2.0;
    const double outside = rho - R;  // > 0: outside the circle
    delta = side * std::atan(L / R) + dr.gain_heading * wrap(path_heading - s.yaw) +
            side * std::atan(dr.gain_lateral * outside / v) - dr.gain_yaw_rate * (s.yaw_rate - side * s.v / R);
  }
  d.steer = std::clamp(delta, -car.max_steer, car.max_steer);
}

}  // namespace tl
