// Private to plant/: the four-wheel car's plant class (bullet_car.cpp: the
// step; bullet_car_build.cpp: the bodies and joints).
#pragma once

#include <btBulletDynamicsCommon.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "car_world.hpp"
#include "plants.hpp"
#include "tractionlab/plant/force_element.hpp"
#include "tractionlab/tire/combined.hpp"

namespace tl::car_detail {

constexpr int kGroupRoad = 1;
constexpr int kGroupCar = 2;

struct CarWheel {
  std::unique_ptr<btRigidBody> body;
  std::unique_ptr<WheelJoint> lean;                    // vehicle.wheel_joint: lean
  std::unique_ptr<btGeneric6DofSpring2Constraint> d6;  // vehicle.wheel_joint: generic6dof
  btTypedConstraint* joint = nullptr;                  // the one in the world
  btVector3 hardpoint;      // wheel centre at the static position, chassis frame
  btTransform frame_b;      // constraint frame in the wheel body
  double static_load = 0.0; // spring preload: the sprung weight on this corner, N
  const SuspensionSpec* susp = nullptr;
  bool front = false, left = false;
  ContactState contact;     // the force element's memory: transient slips, brake-held flag
  double steer = 0.0;       // rad
  btQuaternion steer_q{btVector3(0, 0, 1), 0.0};  // the steer as a turn about chassis z, set with `steer`
  double spin = 0.0;        // integrated relative spin, rad
  double brake_out = 0.0;   // actuator state: brake torque after lag / rate limit, N m
  double z_rel = 0.0, z_rel_rate = 0.0;
};

// One axle's tire (scenario tire, or tire.front / tire.rear): each wheel reads its axle's.
// The lateral channel (lat, comb, peaks found once, c_lat, sigma_y) of the force element.
struct AxleTire : LateralChannel {
  QuarterCarParams tp;           // the longitudinal tire with its transient and low-speed numbers
};

class BulletCar final : public Plant {
 public:
  /// A car in its own world, or in `shared` (another car's world), started
  /// y_offset (m) to the left of the origin.
  explicit BulletCar(const Scenario& sc, CarWorldContext* shared = nullptr, double y_offset = 0.0);
  ~BulletCar() override;
  const PlantState& state() const override { return s_; }
  void step(std::span<const WheelActuation> act, double steer, double dt) override {
    apply_forces(act, steer, dt);
    ctx_->world.stepSimulation(dt, 0);
    after_step(dt);
  }
  std::string name() const override { return "bullet"; }
  /// The two halves of step(), around the world's step (for cars sharing a world).
  void apply_forces(std::span<const WheelActuation> act, double steer, double dt);
  void after_step(double dt) {
    s_.t += dt;
    hold_if_at_rest(dt);
    read_state(dt);
  }

 private:
  void read_state(double dt);
  /// Standstill (force_element.hpp): every body's speeds within the band, the car is at
  /// rest where the tick found it (bullet_car.cpp).
  void hold_if_at_rest(double dt);
  double brake_actuator(CarWheel& w, double command, double dt) const;

  const CarSpec& car_;
  QuarterCarParams tp_;  // rolling resistance, drag and wheel numbers shared with the quarter car (the front tire's)
  std::array<AxleTire, 2> axle_;  // the tires: front, rear
  Road road_;
  double mass_, wheel_mass_, radius_, kt_, ct_;
  double corner_mass_, corner_reduced_mass_;  // M/4 and 1 / (4/M + r^2/I), kg: the masses a wheel's slip speeds move
  std::array<CarWheel, 4> w_;
  PlantState s_;
  btVector3 prev_vel_{0, 0, 0};
  // The bodies (chassis, wheels 0-3) as the tick found them: the standstill test's "before".
  std::array<btTransform, 5> pose0_{};
  std::array<btVector3, 5> lin0_{}, ang0_{};
  double yaw_unwrapped_ = 0.0;

  std::unique_ptr<CarWorldContext> own_;  // the world, unless shared
  CarWorldContext* ctx_;
  btDiscreteDynamicsWorld& world_;
  std::unique_ptr<btStaticPlaneShape> road_shape_;
  std::unique_ptr<btBoxShape> chassis_shape_;
  std::unique_ptr<btCylinderShape> wheel_shape_;
  std::unique_ptr<btRigidBody> road_body_, chassis_;
};


inline btVector3 axis(const btTransform& t, int i) { return t.getBasis().getColumn(i); }

}  // namespace tl::car_detail
