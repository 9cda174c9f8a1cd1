// A scenario file, loaded and validated. Every key is documented with its unit
// in docs/scenarios.md. Loading either returns a complete, checked Scenario or
// throws ScenarioError naming FILE:LINE:COL (or the --set override) and what
// was expected; nothing is half-loaded.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tractionlab/controllers/adaptive_smc.hpp"
#include "tractionlab/controllers/bang_bang.hpp"
#include "tractionlab/controllers/rule_based.hpp"
#include "tractionlab/scenario/names.hpp"
#include "tractionlab/scenario/road.hpp"
#include "tractionlab/scenario/schedule.hpp"
#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/lateral.hpp"
#include "tractionlab/tire/magic_formula.hpp"
#include "tractionlab/tire/mf61.hpp"
#include "tractionlab/tire/tir.hpp"
#include "tractionlab/tire/transient.hpp"

namespace tl {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The closed sets of the scenario. Their names (as written in a scenario) are in
// the registries (scenario/registry.hpp): one row each.
enum class VehicleModel { QuarterCar, Car };
enum class PlantKind { Bullet, BulletHinge, Reference };
enum class ControllerType { None, AdaptiveSmc, BangBang, RuleBased };
enum class TcsActuator { Brake, Engine };
enum class Driveline { Fwd, Rwd, Awd };
enum class WheelJoint { Lean, Generic6Dof };
enum class SteeringMode { OpenLoop, HoldHeading, Line, Circle };

inline constexpr Named<VehicleModel> kVehicleModels[] = {
    {"quarter_car", VehicleModel::QuarterCar, "one wheel carrying `mass`: the paper's plant (docs/model.md)"},
    {"car", VehicleModel::Car, "four wheels on Bullet, from a preset (docs/vehicles.md)"}};
inline constexpr Named<TcsActuator> kTcsActuators[] = {
    {"brake", TcsActuator::Brake, "TCS brakes the spinning wheel; the open differential keeps splitting the engine torque"},
    {"engine", TcsActuator::Engine, "TCS cuts the engine torque: both wheels of the axle get the smaller command"}};
inline constexpr Named<Driveline> kDrivelines[] = {
    {"fwd", Driveline::Fwd, "front-wheel drive"}, {"rwd", Driveline::Rwd, "rear-wheel drive"},
    {"awd", Driveline::Awd, "all-wheel drive, front_share to the front axle"}};
inline constexpr Named<WheelJoint> kWheelJoints[] = {
    {"lean", WheelJoint::Lean, "4 constraint rows (5 at a travel limit), plant/bullet_car.cpp"},
    {"generic6dof", WheelJoint::Generic6Dof, "Bullet's btGeneric6DofSpring2Constraint"}};
inline constexpr Named<SteeringMode> kSteeringModes[] = {
    {"hold_heading", SteeringMode::HoldHeading, "closed loop on the initial heading"},
    {"line", SteeringMode::Line, "closed loop on the line y"},
    {"circle", SteeringMode::Circle, "closed loop on a circle of `radius`"}};
inline constexpr Named<bool> kRollingResistanceForms[] = {
    {"paper", true, "F_rr on the vehicle and r F_rr on the wheel, as eqs. (1)-(2) print it"},
    {"moment", false, "only the moment r F_rr on the wheel (textbook)"}};
inline constexpr Named<bool> kCircleDirections[] = {{"left", true, "centre at +y"}, {"right", false, "centre at -y"}};

/// The plants and the controllers: one row each, with its factory (scenario/registry.hpp).
std::span<const Named<PlantKind>> plant_names();
std::span<const Named<ControllerType>> controller_names();
const char* name_of(VehicleModel v);
const char* name_of(PlantKind v);
const char* name_of(ControllerType v);

/// What a field belongs to, beyond its section (a bit mask).
enum Applies : unsigned { kQuarterCar = 1, kCar = 2, kBothModels = 3 };

inline constexpr const char* kPacejkaB[14] = {"b0", "b1", "b2", "b3", "b4", "b5", "b6", "b7", "b8", "b9", "b10", "b11", "b12", "b13"};
inline constexpr const char* kPacejkaA[18] = {"a0", "a1", "a2", "a3", "a4", "a5", "a6", "a7", "a8",
                                              "a9", "a10", "a11", "a12", "a13", "a14", "a15", "a16", "a17"};
inline constexpr Named<std::string_view> kCameras[] = {
    {"chase", "chase", "behind the vehicle"}, {"side", "side", "beside it, following"},
    {"top", "top", "from above"}, {"trackside", "trackside", "a fixed camera beside the road"}};
inline constexpr Named<std::string_view> kLayouts[] = {
    {"split", "split", "one view per run, stacked"}, {"ghost", "ghost", "all runs in one view, the others translucent"}};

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

/// tire.model: the two coefficient sets of eq. (9), or a .tir property file (MF 6.1).
enum class TireModel { MagicFormula, Pacejka89, Tir };

struct TireSpec {
  TireModel model = TireModel::MagicFormula;  ///< magic_formula | pacejka89 | tir (lon.model follows the first two)
  tire::LongitudinalParams lon{};  ///< tir: the B, C, D, E fit of the file's pure longitudinal curve (derive(), for the controller)
  tire::TransientParams transient{};
  std::optional<double> low_speed_damping;  ///< c0 as given, N s/m; empty (auto): critical damping of the standstill patch spring
  bool damping_auto = true;  ///< derived: !low_speed_damping
  // The car's lateral and combined-slip tire (docs/model.md).
  tire::LateralParams lat{};
  tire::CombinedParams combined{};
  double lateral_relaxation_length = 0.3;  ///< sigma_y, m
  // model tir (docs/tire-mf61.md): the file, its pressure, how the road friction enters.
  std::string tir_file;                   ///< tire.file as written (relative to the scenario file)
  std::optional<double> tir_pressure;     ///< tire.pressure, Pa; empty: the file's INFLPRES
  tire::RoadFriction road_friction = tire::RoadFriction::ScalingFactors;  ///< tire.road_friction
  std::shared_ptr<const tire::TirFile> tir;  ///< the parsed file (the loader reads it); null unless model tir
  bool is_tir() const { return model == TireModel::Tir; }
};

/// The Magic Formula's two parameter sets (tire.model and tire.lateral.model).
inline constexpr Named<tire::Model> kTireModels[] = {
    {"magic_formula", tire::Model::Direct, "direct coefficients B, C, D, E, Sh, Sv (eq. 9)"},
    {"pacejka89", tire::Model::Pacejka89, "Pacejka '89 load-dependent coefficients (b0..b13, a0..a17)"}};
inline constexpr Named<TireModel> kLonTireModels[] = {
    {"magic_formula", TireModel::MagicFormula, "direct coefficients B, C, D, E, Sh, Sv (eq. 9)"},
    {"pacejka89", TireModel::Pacejka89, "Pacejka '89 load-dependent coefficients (b0..b13)"},
    {"tir", TireModel::Tir, "a .tir tyre property file: Magic Formula 6.1 (docs/tire-mf61.md)"}};
inline constexpr Named<tire::RoadFriction> kRoadFrictions[] = {
    {"scaling", tire::RoadFriction::ScalingFactors, "the MF's own way: LMUX, LMUY times mu/mu0 (slip stiffness kept, peak slip moves less)"},
    {"linear", tire::RoadFriction::SimilarityLinear, "F = (mu/mu0) F0(kappa, alpha): eq. (10), the whole curve scaled"},
    {"pacejka", tire::RoadFriction::SimilarityPacejka, "F = (mu/mu0) F0((mu0/mu) kappa, ...): slip stiffness kept, peak slip times mu/mu0"}};
inline constexpr Named<tire::Similarity> kSimilarities[] = {
    {"linear", tire::Similarity::Linear, "F = (mu/mu0) F0(s): eq. (10), what the adaptive law assumes"},
    {"pacejka", tire::Similarity::Pacejka, "F = (mu/mu0) F0((mu0/mu) s): slip stiffness kept"}};
inline constexpr Named<tire::Combination> kCombinations[] = {
    {"friction_ellipse", tire::Combination::FrictionEllipse, "the pure forces scaled onto the friction ellipse"},
    {"weighting_functions", tire::Combination::WeightingFunctions, "the Magic Formula's G_xa, G_yk"}};

template <class V>
void describe(V& v, TireSpec& t) {
  auto& lon = t.lon;
  v.custom("preset", "name or file", "", "", "a tire preset (scenarios/presets/tire/NAME.yaml, or a .yaml path); the section's other keys override it");
  v.req(kBothModels).choice("model", t.model, kLonTireModels, "the longitudinal coefficient set, or a .tir file");
  const char* lon_model = row_of(std::span<const Named<TireModel>>(kLonTireModels), t.model).name;
  const char* lat_model = row_of(std::span<const Named<tire::Model>>(kTireModels), t.lat.model).name;
  const bool tir = t.is_tir();
  v.variant(!tir && lon.model == tire::Model::Direct, "model magic_formula", lon_model, [&] {
    v.req(kBothModels).positive("B", lon.direct.B, "1", "stiffness factor");
    v.req(kBothModels).positive("C", lon.direct.C, "1", "shape factor");
    v.req(kBothModels).positive("D", lon.direct.D, "1", "peak factor: force / F_z at mu0");
    v.req(kBothModels).at_most("E", lon.direct.E, 1.0, "1", "curvature factor", " (E > 1 folds the curve back)");
    v.number("Sh", lon.direct.Sh, "1", "horizontal shift, slip units");
    v.number("Sv", lon.direct.Sv, "1", "vertical shift, force / F_z");
  });
  v.variant(tir, "model tir", lon_model, [&] {
    v.req(kBothModels).text("file", t.tir_file, "the .tir file (MF 6.1, 6.2, 5.2, PAC2002), relative to the scenario file; every wheel");
    v.def("the file's INFLPRES").positive("pressure", t.tir_pressure, "Pa", "inflation pressure");
    v.def("scaling").choice("road_friction", t.road_friction, kRoadFrictions, "how the road friction mu / mu0 enters the MF (docs/tire-mf61.md)");
  });
  v.positive("mu0", lon.mu0, "1", "the friction the coefficients were fitted on");
  v.variant(!tir, "model magic_formula | pacejka89", lon_model, [&] {
    v.choice("similarity", lon.similarity, kSimilarities, "how the road friction mu scales the curve");
  });
  v.positive("relaxation_length", t.transient.relaxation_length, "m", "sigma: transient slip's relaxation length");
  v.def("auto").nonneg_or_auto("low_speed_damping", t.low_speed_damping, "N s/m", "c0 of the low-speed damping; auto: critical damping of the standstill patch spring");
  v.positive("low_speed_velocity", t.transient.v_low, "m/s", "speed below which the damping fades in");
  // (The variant outside model_only: a quarter car's tir tire refuses these keys too.)
  v.variant(!tir, "model magic_formula | pacejka89", lon_model, [&] {
  v.model_only(kCar, " (the quarter car has no lateral force)", [&] {
    v.req(kCar).section("lateral", "the lateral curve (car)", [&] {
      v.def("magic_formula").choice("model", t.lat.model, kTireModels, "the lateral coefficient set");
      v.variant(t.lat.model == tire::Model::Direct, "model magic_formula", lat_model, [&] {
        v.req(kCar).positive("B", t.lat.direct.B, "1/rad", "stiffness factor");
        v.req(kCar).positive("C", t.lat.direct.C, "1", "shape factor");
        v.req(kCar).positive("D", t.lat.direct.D, "1", "peak factor: force / F_z at mu0");
        v.req(kCar).at_most("E", t.lat.direct.E, 1.0, "1", "curvature factor", "");
        v.number("Sh", t.lat.direct.Sh, "rad", "horizontal shift");
        v.number("Sv", t.lat.direct.Sv, "1", "vertical shift, force / F_z");
      });
      v.variant(t.lat.model == tire::Model::Pacejka89, "model pacejka89", lat_model, [&] {
        for (std::size_t i = 0; i < t.lat.a89.size(); ++i)
          v.req(kCar).number(kPacejkaA[i], t.lat.a89[i], "", "Pacejka '89 lateral coefficient");
      });
    });
    v.choice("combined", t.combined.method, kCombinations, "combined slip");
  });
  });
  v.model_only(kCar, " (the quarter car has no lateral force)", [&] {
    v.positive("lateral_relaxation_length", t.lateral_relaxation_length, "m", "sigma_y");
  });
  v.variant(!tir && lon.model == tire::Model::Pacejka89, "model pacejka89", lon_model, [&] {
    for (std::size_t i = 0; i < lon.b89.size(); ++i) v.req(kBothModels).number(kPacejkaB[i], lon.b89[i], "", "Pacejka '89 longitudinal coefficient");
  });
  v.rule({"b0"}, true, [&] { return tir || lon.model != tire::Model::Pacejka89 || lon.b89[0] > 0.0; }, "'{P}.b0' (shape factor C) must be > 0");
}

struct DriverSpec {
  Schedule brake_torque = Schedule::constant(0.0);  ///< quarter car: N m, magnitude, piecewise linear in t
  Schedule drive_torque = Schedule::constant(0.0);  ///< quarter car: N m, positive forward, piecewise linear in t
  Schedule brake_pedal = Schedule::constant(0.0);   ///< car: 0..1, piecewise linear in t
  Schedule throttle = Schedule::constant(0.0);      ///< car: 0..1, piecewise linear in t
  Schedule steering = Schedule::constant(0.0);      ///< car: steering-wheel angle, deg, positive left, piecewise linear in t
  SteeringMode steering_mode = SteeringMode::OpenLoop;  ///< open_loop | hold_heading | line | circle
  double line_y = 0.0;           ///< line: the lateral position to hold, m
  double circle_radius = 40.0;   ///< circle: m
  bool circle_left = true;       ///< circle: turning left (centre at +y)
  double gain_heading = 1.0;     ///< closed loop: road-wheel rad per rad of heading error
  double gain_lateral = 0.5;     ///< closed loop: Stanley gain on the lateral error, 1/s (atan(k e / v))
  double gain_yaw_rate = 0.1;    ///< closed loop: damping, rad per rad/s of yaw-rate error
};

template <class V>
void describe(V& v, DriverSpec& d) {
  v.when(kQuarterCar, [&] {
    v.schedule_nonneg("brake_torque", d.brake_torque, Schedule::Kind::Linear, "N m", "brake torque demand against t (magnitude)");
    v.schedule("drive_torque", d.drive_torque, Schedule::Kind::Linear, "N m", "drive torque demand against t, positive forward");
  });
  v.when(kCar, [&] {
    v.schedule_unit("brake_pedal", d.brake_pedal, "1", "brake pedal against t, 0..1");
    v.schedule_unit("throttle", d.throttle, "1", "throttle against t, 0..1");
    v.custom("steering", "schedule or mapping", "deg", "0", "steering-wheel angle against t (positive left), or a closed-loop driver {mode: hold_heading | line | circle, ...}");
  });
}

/// The closed-loop steering driver (driver.steering as a mapping).
template <class V>
void describe_steering(V& v, DriverSpec& d) {
  v.req(kCar).choice("mode", d.steering_mode, kSteeringModes, "the closed-loop driver");
  v.number("y", d.line_y, "m", "line: the lateral position to hold");
  v.positive("radius", d.circle_radius, "m", "circle: the radius");
  v.choice("direction", d.circle_left, kCircleDirections, "circle: the side of the centre");
  v.nonneg("gain_heading", d.gain_heading, "1", "road-wheel rad per rad of heading error");
  v.nonneg("gain_lateral", d.gain_lateral, "1/s", "Stanley gain on the lateral error (atan(k e / v))");
  v.nonneg("gain_yaw_rate", d.gain_yaw_rate, "s", "damping: rad per rad/s of yaw-rate error");
}

struct ControllerSpec {
  ControllerType type = ControllerType::None;  ///< none | adaptive_smc | bang_bang | rule_based
  ctrl::BangBangParams bang_bang{};
  ctrl::RuleBasedAbsParams rule_based{};
  ctrl::AdaptiveSmcParams smc{};    ///< its model is filled from the vehicle and tire
  double rate = 1000.0;             ///< control ticks per second, Hz
  TcsActuator tcs_actuator = TcsActuator::Brake;  ///< car: brake (TCS brakes the spinning wheel) | engine (TCS cuts the engine torque)
};

template <class V>
void describe(V& v, ControllerSpec& cs) {
  auto& p = cs.smc;
  // A law's own keys; with type none every law's keys are accepted (and unused), so
  // that `--set controller.type=none` switches a configured controller off.
  auto law = [&](ControllerType t, auto&& fn) {
    v.variant(cs.type == t || cs.type == ControllerType::None, std::string("type ") + name_of(t), name_of(cs.type), fn);
  };
  v.custom("type", "choice", "", "none", "the law on these wheels (read first: it decides the other keys)");
  {
    // One reference for every law: its sign picks the adaptive law's braking or traction branch.
    v.open_set("slip_ref", -1.0, 1.0, "1", "slip reference: > 0 braking (ABS), < 0 traction (TCS); the baselines' threshold (> 0)",
               [&] { return p.slip_ref_braking ? p.slip_ref_braking : p.slip_ref_traction; },
               [&](double s, auto&& fail) {
                 if (s == 0.0) fail("'{K}' must not be 0 (> 0 braking, < 0 traction)");
                 p.slip_ref_braking.reset();
                 p.slip_ref_traction.reset();
                 if (s > 0.0) p.slip_ref_braking = s;
                 else p.slip_ref_traction = s;
                 if (s > 0.0) cs.bang_bang.slip_ref = cs.rule_based.slip_threshold = s;
                 else if (cs.type == ControllerType::BangBang || cs.type == ControllerType::RuleBased)
                   fail(std::string("'{K}' must be > 0: ") + name_of(cs.type) + " is an ABS (braking) controller");
               });
  }
  law(ControllerType::AdaptiveSmc, [&] {
    v.open_set("slip_ref_traction", -1.0, 0.0, "1", "the traction reference beside a positive slip_ref",
               [&] { return p.slip_ref_traction; },
               [&](double s, auto&& fail) {
                 if (v.given("slip_ref") && p.slip_ref_traction && !p.slip_ref_braking)
                   fail("slip_ref is already the traction reference (negative); give slip_ref_traction only with a positive slip_ref");
                 p.slip_ref_traction = s;
               });
    describe(v, p);
  });
  {
    v.nonneg_set("min_speed", "m/s", "no regulation below v* = max(v, r w)", [&] { return p.min_speed; },
                 [&](double s) { p.min_speed = cs.bang_bang.min_speed = cs.rule_based.min_speed = s; });
  }
  v.when(kCar, [&] { v.choice("tcs_actuator", cs.tcs_actuator, kTcsActuators, "how TCS acts on a spinning driven wheel"); });
  law(ControllerType::BangBang, [&] { describe(v, cs.bang_bang); });
  law(ControllerType::RuleBased, [&] { describe(v, cs.rule_based); });
}

struct SimSpec {
  // (The keys are described below, after Scenario: their rules read the controller.)
  PlantKind plant = PlantKind::Bullet;  ///< bullet (one body, reduced coordinates) | bullet_hinge (two bodies, hinge) | reference (eqs. 1-2 integrated directly; old name ode)
  double dt = 0.001;                ///< physics step, s
  double duration = 4.0;            ///< s
  double stop_speed = 0.1;          ///< m/s: the run ends below it (after run_after_stop)
  double run_after_stop = 0.0;      ///< keep simulating this long after the stop, s
  std::optional<int> solver_iterations;  ///< Bullet's sequential-impulse iterations a step; empty: 5 for the car, 10 for bullet_hinge
  std::optional<double> output_rate;  ///< CSV rows per second, Hz; empty: every physics step
};

template <class V>
void describe(V& v, SimSpec& s) {
  v.choice("plant", s.plant, plant_names(), "the plant (the car runs on bullet)");
  v.positive("dt", s.dt, "s", "physics step (at most 0.01)");
  v.req(kBothModels).positive("duration", s.duration, "s", "simulated time (at most 1e9 steps)");
  v.nonneg("stop_speed", s.stop_speed, "m/s", "the run ends below it (after run_after_stop)");
  v.nonneg("run_after_stop", s.run_after_stop, "s", "keep simulating this long after the stop");
  v.def("every step").positive("output_rate", s.output_rate, "Hz", "CSV rows per second (a whole number of steps apart)");
  v.def("5 car, 10 bullet_hinge").whole("solver_iterations", s.solver_iterations, 1, 1000, "", false, "1", "Bullet's sequential-impulse iterations a step");
}

struct MetricsSpec {
  double slip_band = 0.03;    ///< |s - s_ref| counted as on target, 1
  double settle_time = 0.2;   ///< ignored after each activation, s
  std::optional<double> window_from, window_to;  ///< window_decel_mps2 over [from, to], s
  double rest_settle = 0.5;   ///< the at-rest metrics start this long after the stop, s
  bool adhesion_utilisation = false;  ///< also compute k_m and epsilon (ECE R13-H; extra runs without ABS)
};

template <class V>
void describe(V& v, MetricsSpec& m) {
  v.positive("slip_band", m.slip_band, "1", "|s - s_ref| counted as on target");
  v.nonneg("settle_time", m.settle_time, "s", "ignored after each activation");
  v.window("window", m.window_from, m.window_to, "s", "[t_from, t_to] of window_decel_mps2");
  v.nonneg("rest_settle", m.rest_settle, "s", "the at-rest metrics start this long after the stop");
  v.flag("adhesion_utilisation", m.adhesion_utilisation, "also compute k_m and epsilon (ECE R13-H; extra runs without ABS)");
}

struct RenderSpec {
  bool enabled = false;       ///< a `render:` section was given
  double fps = 30.0;          ///< frames per simulated second
  int width = 1280;           ///< px
  int height = 720;           ///< px
  std::string camera = "side";  ///< chase | side | top | trackside
  bool hud = true;
  bool forces = false;           ///< arrows of each tire's F_x, F_y
  double skid_threshold = 0.3;   ///< slip above which a tire leaves a skid mark, 1
  std::string layout = "split";  ///< compare: split | ghost
};

template <class V>
void describe(V& v, RenderSpec& r) {
  v.positive("fps", r.fps, "1/s", "frames per simulated second");
  v.whole("width", r.width, 16, 7680, "pixels", true, "px", "frame width");
  v.whole("height", r.height, 16, 7680, "pixels", true, "px", "frame height");
  v.choice_text("camera", r.camera, kCameras, "the camera");
  v.flag("hud", r.hud, "slip bars, mu, brake torque, ABS/TCS lamps");
  v.flag("forces", r.forces, "arrows of each tire's F_x and F_y in the road plane, scaled to F_z");
  v.nonneg("skid_threshold", r.skid_threshold, "1", "slip above which a tire leaves a skid mark (the car: sqrt(s^2 + tan^2 alpha))");
  v.choice_text("layout", r.layout, kLayouts, "compare: one view per run (split) or all runs in one view (ghost)");
}

struct Expectation {
  std::string metric;
  std::optional<double> min, max;
  std::string where;  ///< FILE:LINE:COL of the entry, for messages
};

struct Scenario {
  bool car() const { return vehicle.model == VehicleModel::Car; }
  std::string file;  ///< path it was loaded from
  std::string name;
  std::string description;
  VehicleSpec vehicle;
  TireSpec tire;
  Road road;
  double initial_speed = 0.0;  ///< m/s, forward
  DriverSpec driver;
  ControllerSpec controller;          ///< the quarter car's wheel; the car's front axle
  ControllerSpec controller_rear;     ///< the car's rear axle (controller.rear overrides; else = controller)
  SimSpec sim;
  MetricsSpec metrics;
  RenderSpec render;
  std::vector<Expectation> expect;
};

/// The road section: friction in time, by distance, by area; grade.
template <class V>
void describe(V& v, Road& r) {
  v.schedule_positive("mu", r.mu_time, Schedule::Kind::Constant, "1", "friction: a number, or [[t s, mu], ...] piecewise constant in time");
  v.custom("mu_zones", "list of [x m, mu]", "1", "", "friction by distance: [[x_start m, mu], ...], piecewise constant");
  v.custom("areas", "list of areas", "", "", "rectangles {x, y, mu}, split {split: {left, right, y}}, checkerboards {x, y, checkerboard: {size, mu}}; the last one that contains the point wins");
  v.closed("grade", r.grade, -0.5, 0.5, "1", "rise per metre along +x (car)", " (rise per metre: 0.1 is 10 %)");
}

/// The whole file: sections, in the order of the "expected one of" messages.
template <class V>
void describe(V& v, Scenario& sc) {
  v.req(kBothModels).text("name", sc.name, "identifier; the default output folder is results/<name>");
  v.text("description", sc.description, "free text");
  v.req(kBothModels).section("vehicle", "the plant: quarter car or car", [&] { describe(v, sc.vehicle); });
  v.req(kBothModels).section("tire", "tire force element (the car: default from its preset)", [&] { describe(v, sc.tire); });
  v.req(kBothModels).section("road", "friction", [&] { describe(v, sc.road); });
  v.req(kBothModels).custom("initial", "mapping", "", "", "initial state: {speed: m/s} or {speed_kmh: km/h}");
  v.req(kBothModels).section("driver", "the driver's demands", [&] { describe(v, sc.driver); });
  v.custom("controller", "mapping", "", "{type: none}", "the law on every wheel; the car: per-axle overrides front, rear");
  v.req(kBothModels).section("sim", "plant, step, duration, stop", [&] { describe(v, sc.sim); });
  v.section("metrics", "settings of the metrics", [&] { describe(v, sc.metrics); });
  v.section("render", "frames and video (docs/rendering.md)", [&] { describe(v, sc.render); });
  v.custom("expect", "mapping", "", "", "bounds on metrics: METRIC: {min, max}");
}

/// One `--set key.path=value` override; value is YAML (a scalar, a flow list or map).
struct Override {
  std::string path;
  std::string value;
};

/// Parse "key.path=value" (throws ScenarioError).
Override parse_override(const std::string& arg);

/// Load and validate. Throws ScenarioError with "FILE:LINE:COL: what (expected ...)".
Scenario load_scenario(const std::string& file, const std::vector<Override>& overrides = {});
/// The same from text already in memory (`file` names it in messages).
Scenario load_scenario_text(const std::string& text, const std::string& file,
                            const std::vector<Override>& overrides = {});

}  // namespace tl
