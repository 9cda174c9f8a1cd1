// The `vehicle:` section: the quarter car's and the car's parameters and their field
// descriptions (describe(): the keys, checks, units, meanings). Part of scenario.hpp.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tractionlab/scenario/choices.hpp"
#include "tractionlab/scenario/schedule.hpp"

namespace tl {

/// One axle's suspension (per wheel, along the chassis z axis).
struct SuspensionSpec {
  double stiffness = 26000.0;  ///< spring rate, N/m
  double damping = 2000.0;     ///< N s/m
  double travel_bump = 0.08;   ///< allowed compression from the static position, m
  double travel_rebound = 0.10;///< allowed extension from the static position, m
  double anti_roll = 0.0;      ///< anti-roll bar rate, N/m of left-right travel difference
};

template <class V>
void describe(V& v, SuspensionSpec& p) {
  v.positive("stiffness", p.stiffness, "N/m", "spring rate per wheel, along the chassis z axis");
  v.nonneg("damping", p.damping, "N s/m", "damper rate per wheel");
  v.positive("travel_bump", p.travel_bump, "m", "allowed compression from the static position");
  v.positive("travel_rebound", p.travel_rebound, "m", "allowed extension from the static position");
  v.nonneg("anti_roll", p.anti_roll, "N/m", "anti-roll bar rate per metre of left-right travel difference");
}

/// The four-wheel car (vehicle.model: car). Wheels 0..3: front-left, front-right, rear-left, rear-right.
struct CarSpec {
  double cg_to_front = 1.2;     ///< a: CG to front axle along x, m (b = wheelbase - a)
  double wheelbase = 2.7;       ///< L, m
  double track_front = 1.55;    ///< m
  double track_rear = 1.55;     ///< m
  double cg_height = 0.55;      ///< h: whole-car CG above the ground at rest, m
  double inertia_xx = 550.0;    ///< sprung body roll inertia about its CG, kg m^2
  double inertia_yy = 2400.0;   ///< pitch, kg m^2
  double inertia_zz = 2600.0;   ///< yaw, kg m^2
  double body_length = 4.6, body_width = 1.8, body_height = 1.4;  ///< drawing only, m
  SuspensionSpec front{}, rear{};
  // Brakes (per wheel): pedal 1 gives max_torque_front on each front wheel, max_torque_rear on each rear one.
  double brake_max_front = 2500.0;  ///< N m per front wheel at full pedal
  double brake_max_rear = 1200.0;   ///< N m per rear wheel at full pedal
  double brake_lag = 0.0;           ///< first-order hydraulic lag of each wheel's brake torque, s (0 = none)
  double brake_rate_limit = 0.0;    ///< max rate of change of each wheel's brake torque, N m/s (0 = none)
  // Driveline: an ideal open differential splits the torque equally between the wheels of an axle.
  Driveline driveline = Driveline::Fwd;  ///< fwd | rwd | awd
  double awd_front_share = 0.5;     ///< awd: share of the engine torque to the front axle, 1
  Schedule engine_torque = Schedule::constant(2500.0);  ///< total torque to the driven wheels at full throttle against speed, N m (x: m/s)
  double steering_ratio = 16.0;     ///< steering-wheel angle / road-wheel angle, 1
  WheelJoint wheel_joint = WheelJoint::Lean;  ///< lean (4 rows, bullet_car.cpp) | generic6dof (btGeneric6DofSpring2Constraint)
  double max_steer = 0.6;           ///< road-wheel steer limit, rad
};

/// The car's own keys of `vehicle` (after the quarter car's).
template <class V>
void describe(V& v, CarSpec& c) {
  v.positive("cg_to_front", c.cg_to_front, "m", "a: CG to front axle along x (b = wheelbase - a)");
  v.positive("wheelbase", c.wheelbase, "m", "L");
  v.positive("track_front", c.track_front, "m", "front track width");
  v.positive("track_rear", c.track_rear, "m", "rear track width");
  v.positive("cg_height", c.cg_height, "m", "h: whole-car CG above the ground at rest");
  v.section("inertia", "sprung body inertia about its CG", [&] {
    v.positive("xx", c.inertia_xx, "kg m^2", "roll");
    v.positive("yy", c.inertia_yy, "kg m^2", "pitch");
    v.positive("zz", c.inertia_zz, "kg m^2", "yaw");
  });
  v.section("suspension", "per axle, per wheel", [&] {
    v.section("front", "front axle", [&] { describe(v, c.front); });
    v.section("rear", "rear axle", [&] { describe(v, c.rear); });
  });
  v.section("brakes", "per wheel, pedal 1 gives the max torque", [&] {
    v.positive("max_torque_front", c.brake_max_front, "N m", "each front wheel at full pedal");
    v.nonneg("max_torque_rear", c.brake_max_rear, "N m", "each rear wheel at full pedal");
    v.nonneg("lag", c.brake_lag, "s", "first-order hydraulic lag of each wheel's brake torque (0: none)");
    v.nonneg("rate_limit", c.brake_rate_limit, "N m/s", "max rate of change of each wheel's brake torque (0: none)");
  });
  v.section("driveline", "an ideal open differential per axle", [&] {
    v.choice("type", c.driveline, kDrivelines, "driven axles");
    v.closed("front_share", c.awd_front_share, 0.0, 1.0, "1", "awd: share of the engine torque to the front axle");
    v.schedule_nonneg("engine_torque", c.engine_torque, Schedule::Kind::Linear, "N m (x: m/s)",
                      "total torque to the driven wheels at full throttle, against speed");
  });
  v.positive("steering_ratio", c.steering_ratio, "1", "steering-wheel angle / road-wheel angle");
  v.positive("max_steer", c.max_steer, "rad", "road-wheel steer limit");
  v.section("body", "drawing only", [&] {
    v.positive("length", c.body_length, "m", "body length");
    v.positive("width", c.body_width, "m", "body width");
    v.positive("height", c.body_height, "m", "body height");
  });
  v.choice("wheel_joint", c.wheel_joint, kWheelJoints, "the wheel's joint to the chassis");
  v.rule({"cg_to_front"}, true, [&] { return c.cg_to_front < c.wheelbase; },
         "'vehicle.cg_to_front' must lie between the axles (< wheelbase)");
}

struct VehicleSpec {
  VehicleModel model = VehicleModel::QuarterCar;
  std::string preset;               ///< car: the vehicle preset it was built from (scenarios/presets/vehicle/)
  double mass = 400.0;              ///< M, total mass carried by the wheel (chassis + wheel), kg
  double wheel_mass = 20.0;         ///< part of `mass` in the wheel body, kg
  double wheel_inertia = 1.3;       ///< I about the axle, kg m^2
  double wheel_radius = 0.3;        ///< effective rolling radius r, m
  double wheel_width = 0.2;         ///< m (drawing only)
  double air_drag = 0.3;            ///< c_air, F_air = c_air v^2, N s^2/m^2
  double c1 = 0.01;                 ///< rolling resistance eta(v) = c1 + c2 v^2, 1
  double c2 = 6.5e-6;               ///< s^2/m^2
  bool rr_paper_form = true;        ///< paper: F_rr on the vehicle and r F_rr on the wheel (eqs. 1-2); false (moment): r F_rr on the wheel only
  double wheel_viscous_friction = 0.0;  ///< f_w, N m s
  double max_brake_torque = 5000.0; ///< T_max, N m
  double tire_vertical_stiffness = 2.0e5;  ///< k_z, N/m (bullet plant)
  std::optional<double> tire_vertical_damping;  ///< c_z, N s/m; empty: 0.5 of critical for the mass M
  CarSpec car{};                    ///< model car only
};

template <class V>
void describe(V& v, VehicleSpec& s) {
  v.custom("model", "choice", "", "quarter_car", "quarter_car | car (read first: it decides the other keys)");
  v.req(kQuarterCar).positive("mass", s.mass, "kg", "M, total mass carried by the wheel(s): chassis plus wheels, so F_z = M g at rest");
  v.def("min(20, 0.1 M)").positive("wheel_mass", s.wheel_mass, "kg", "the part of `mass` in each wheel body (< M; the quarter car's bullet_hinge plant and the car)");
  v.req(kQuarterCar).positive("wheel_inertia", s.wheel_inertia, "kg m^2", "I about the axle");
  v.req(kQuarterCar).positive("wheel_radius", s.wheel_radius, "m", "effective rolling radius r");
  v.positive("wheel_width", s.wheel_width, "m", "drawing only");
  v.nonneg("air_drag", s.air_drag, "N s^2/m^2", "c_air: F_air = c_air v^2 on the chassis");
  v.section("rolling_resistance", "eta(v) = c1 + c2 v^2, F_rr = eta F_z (eqs. 4-5)", [&] {
    v.nonneg("c1", s.c1, "1", "eta at rest");
    v.nonneg("c2", s.c2, "s^2/m^2", "speed term");
    v.choice("form", s.rr_paper_form, kRollingResistanceForms, "where F_rr acts (docs/model.md)");
  });
  v.nonneg("wheel_viscous_friction", s.wheel_viscous_friction, "N m s", "f_w: torque -f_w w on the wheel");
  v.positive("max_brake_torque", s.max_brake_torque, "N m", "T_max: the brake torque always lies in [0, T_max]");
  v.positive("tire_vertical_stiffness", s.tire_vertical_stiffness, "N/m", "k_z of the vertical tire spring");
  v.def("0.5 x 2 sqrt(k_z M)").nonneg("tire_vertical_damping", s.tire_vertical_damping, "N s/m", "c_z");
  v.when(kCar, [&] {
    v.custom("preset", "name or file", "", "required", "the vehicle preset (scenarios/presets/vehicle/NAME.yaml, or a .yaml path relative to the scenario); its keys are the defaults");
    describe(v, s.car);
  });
}

}  // namespace tl
