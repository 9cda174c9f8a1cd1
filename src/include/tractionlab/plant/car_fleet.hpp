// Several cars in one Bullet world: the scaling benchmark's plant (bench/), and a
// way to run identical cars side by side. Each car is the `vehicle.model: car`
// plant of the scenario, started `spacing` metres to the left of the one before;
// the cars never touch (tires are force elements and the bodies collide with
// nothing), so each drives as it would alone in its world (tested).
#pragma once

#include <memory>
#include <span>

#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"

namespace tl {

class CarFleet {
 public:
  /// n cars of the scenario's car (vehicle.model must be car), spacing m apart along +y.
  CarFleet(const Scenario& sc, int n, double spacing);
  ~CarFleet();
  int size() const;
  /// Car i's state (its y includes i * spacing).
  const PlantState& state(int i) const;
  /// One tick of dt for every car: act holds 4 wheels per car in car order, steer
  /// one road-wheel angle per car (rad, positive left); then one world step.
  void step(std::span<const WheelActuation> act, std::span<const double> steer, double dt);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tl
