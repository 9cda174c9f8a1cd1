// Mirror symmetry of the car (issue 12, section 4): a road mirrored left to right
// gives the mirrored run, wheel for wheel, to 1e-9, for every controller, with ideal
// sensing and with seeded sensors (the mirrored run draws the mirrored streams); a
// symmetric road gives a symmetric run. The mirror: y -> -y, yaw -> -yaw, wheel
// 0 <-> 1 and 2 <-> 3, lateral forces and slip angles change sign.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tractionlab/sim/simulation.hpp"

namespace tl {
namespace {

std::string car_yaml(const std::string& road, const std::string& controller, const std::string& sensors) {
  return "name: mirror\n"
         "vehicle: {model: car, preset: sedan}\n"
         "road: " + road + "\n"
         "initial: {speed_kmh: 80}\n"
         "driver:\n"
         "  brake_pedal: [[0, 0], [0.2, 0], [0.4, 1.0]]\n"
         "  steering: {mode: hold_heading}\n"
         "controller: " + controller + "\n" + sensors +
         "sim: {duration: 2.5, stop_speed: 0.5}\n";
}

constexpr int kMirror[4] = {1, 0, 3, 2};

// Every step: b is a's mirror image (to tol, relative to 1 + |value|).
void expect_mirrored(const std::string& a_yaml, const std::string& b_yaml, double tol, const std::string& what) {
  Simulation a(load_scenario_text(a_yaml, "a.yaml"), nullptr), b(load_scenario_text(b_yaml, "b.yaml"), nullptr);
  double worst = 0.0;
  std::string worst_what;
  auto check = [&](double x, double y, const char* name) {
    const double e = std::abs(x - y) / (1.0 + std::abs(x));
    if (e > worst) {
      worst = e;
      worst_what = std::string(name) + " at t = " + std::to_string(a.t());
    }
  };
  long steps = 0;
  while (!a.done() && !b.done()) {
    a.step();
    b.step();
    ++steps;
    const PlantState& sa = a.state();
    const PlantState& sb = b.state();
    check(sa.x, sb.x, "x");
    check(sa.y, -sb.y, "y");
    check(sa.v, sb.v, "v");
    check(sa.vy, -sb.vy, "vy");
    check(sa.yaw, -sb.yaw, "yaw");
    check(sa.yaw_rate, -sb.yaw_rate, "yaw rate");
    check(sa.roll, -sb.roll, "roll");
    for (int i = 0; i < 4; ++i) {
      const WheelState& wa = sa.wheels[static_cast<std::size_t>(i)];
      const WheelState& wb = sb.wheels[static_cast<std::size_t>(kMirror[i])];
      check(wa.omega, wb.omega, "omega");
      check(wa.fx, wb.fx, "fx");
      check(wa.fy, -wb.fy, "fy");
      check(a.command(static_cast<std::size_t>(i)).brake_torque, b.command(static_cast<std::size_t>(kMirror[i])).brake_torque, "brake torque");
    }
    if (a.sensors() && b.sensors()) {
      check(a.sensors()->v_ref(), b.sensors()->v_ref(), "v_ref");
      check(a.sensors()->ay(), -b.sensors()->ay(), "ay sensed");
      for (int i = 0; i < 4; ++i) check(a.sensors()->wheel_speed(static_cast<std::size_t>(i)), b.sensors()->wheel_speed(static_cast<std::size_t>(kMirror[i])), "sensed wheel speed");
    }
  }
  EXPECT_TRUE(a.done() && b.done()) << what;
  EXPECT_GT(steps, 2000) << what;
  EXPECT_LE(worst, tol) << what << ": worst " << worst_what;
}

const char* const kControllers[] = {
    "{type: adaptive_smc, slip_ref: 0.12, min_speed: 2.0}",
    "{type: rule_based, slip_ref: 0.12, min_speed: 2.0}",
    "{type: bang_bang, slip_ref: 0.12, min_speed: 2.0}",
    "{type: none}",
};

const std::string kSensors =
    "sensors:\n"
    "  seed: 5\n"
    "  wheel: {teeth: 48, noise: 0.02}\n"
    "  accel: {noise: 0.05, bias: 0.01}\n"
    "  lateral: {noise: 0.05}\n"
    "  yaw_rate: {noise: 0.002}\n";
const std::string kSensorsMirrored = kSensors + "  mirror: true\n";

TEST(Mirror, SplitMuRoadMirroredGivesTheMirroredRun) {
  const std::string left = "{mu: 1.0, areas: [{split: {left: 0.3, right: 0.9, y: 0.0}, x: [-10, 400]}]}";
  const std::string right = "{mu: 1.0, areas: [{split: {left: 0.9, right: 0.3, y: 0.0}, x: [-10, 400]}]}";
  for (const char* c : kControllers) {
    expect_mirrored(car_yaml(left, c, ""), car_yaml(right, c, ""), 1e-9, std::string("ideal, ") + c);
    expect_mirrored(car_yaml(left, c, kSensors), car_yaml(right, c, kSensorsMirrored), 1e-9, std::string("sensors, ") + c);
  }
}

TEST(Mirror, SymmetricRoadGivesASymmetricRun) {
  // A uniform road is its own mirror image: the run must be its own mirror image.
  for (const char* c : kControllers) {
    const std::string y = car_yaml("{mu: 0.8}", c, "");
    expect_mirrored(y, y, 1e-9, std::string("uniform, ") + c);
    expect_mirrored(car_yaml("{mu: 0.8}", c, kSensors), car_yaml("{mu: 0.8}", c, kSensorsMirrored), 1e-9,
                    std::string("uniform, sensors, ") + c);
  }
}

}  // namespace
}  // namespace tl
