// Scenario texts shared by the plant tests (car_test.cpp, quarter_car_test.cpp,
// standstill_test.cpp): the quarter car of the paper's dimensions and the sedan with the
// scenario library's tire.
#pragma once

#include <string>

namespace tl::test {

/// The quarter car (400 kg, r = 0.3 m, the paper's B C D E tire, mu 0.8), rolling free at
/// `speed` (m/s) for 5 s.
inline std::string quarter_car_yaml(const std::string& speed) {
  return R"(name: qc
vehicle: {mass: 400, wheel_inertia: 1.3, wheel_radius: 0.3, air_drag: 0.3, rolling_resistance: {c1: 0.01, c2: 6.5e-6}}
tire: {model: magic_formula, B: 10, C: 1.9, D: 1.0, E: 0.97}
road: {mu: 0.8}
initial: {speed: )" + speed + R"(}
driver: {brake_torque: 0}
sim: {duration: 5}
)";
}

/// A sedan on a uniform road with the scenario library's tire; `extra` is appended.
inline std::string sedan_yaml(const std::string& extra) {
  return R"(name: car
vehicle: {model: car, preset: sedan}
tire:
  model: magic_formula
  B: 10
  C: 1.9
  D: 1.0
  E: 0.9
  similarity: linear
  lateral: {B: 12, C: 1.3, D: 1.0, E: -1.0}
)" + extra;
}

}  // namespace tl::test
