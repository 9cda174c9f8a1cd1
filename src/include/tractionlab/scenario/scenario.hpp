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
#include "tractionlab/scenario/brakes_spec.hpp"
#include "tractionlab/scenario/choices.hpp"
#include "tractionlab/scenario/road.hpp"
#include "tractionlab/scenario/schedule.hpp"
#include "tractionlab/scenario/sensor_spec.hpp"
#include "tractionlab/scenario/tire_spec.hpp"
#include "tractionlab/scenario/vehicle_spec.hpp"

namespace tl::ctrl {
class PluginLibrary;  // tractionlab/controllers/plugin.hpp
}

namespace tl {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};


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
  ControllerType type = ControllerType::None;  ///< none | adaptive_smc | bang_bang | rule_based | plugin
  ctrl::BangBangParams bang_bang{};
  ctrl::RuleBasedAbsParams rule_based{};
  ctrl::AdaptiveSmcParams smc{};    ///< its model is filled from the vehicle and tire
  double rate = 1000.0;             ///< control ticks per second, Hz
  double delay = 0.0;               ///< ECU computation delay: a command acts this long after its tick, s (whole physics steps)
  TcsActuator tcs_actuator = TcsActuator::Brake;  ///< car: brake (TCS brakes the spinning wheel) | engine (TCS cuts the engine torque)
  std::string library;  ///< plugin: the shared library as written (docs/plugins.md: a path relative to the scenario, or a bare name searched)
  std::map<std::string, std::string> params;  ///< plugin: name -> value as written (text; numbers as their YAML text)
  std::shared_ptr<const ctrl::PluginLibrary> plugin;  ///< plugin: the library, loaded by the loader (load_plugins)
  std::size_t plugin_diagnostics = 0;  ///< plugin: diagnostics an instance declares (extra CSV columns per wheel)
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
  law(ControllerType::Plugin, [&] {
    v.text("library", cs.library, "plugin: its shared library (.so): a path relative to the scenario, or a bare name searched in TRACTIONLAB_PLUGIN_PATH and the plugin folders (docs/plugins.md)");
    v.params("params", cs.params, "plugin: its parameters, NAME: number or text (passed to its create() as text)");
  });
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
  TireSpec tire;  ///< the tire (the car: every wheel, or the front axle's where tire.front / tire.rear is given)
  std::optional<TireSpec> tire_rear;  ///< car: the rear axle's tire (tire.rear over tire); empty: the same as `tire`
  const TireSpec& rear_tire() const { return tire_rear ? *tire_rear : tire; }
  Road road;
  double initial_speed = 0.0;  ///< m/s, forward
  DriverSpec driver;
  ControllerSpec controller;          ///< the quarter car's wheel; the car's front axle
  ControllerSpec controller_rear;     ///< the car's rear axle (controller.rear overrides; else = controller)
  SensorSpec sensors;                 ///< what the ECU senses (absent: ideal sensing)
  BrakesSpec brakes;                  ///< the brake actuator (torque | hydraulic modulator)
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
  v.section("sensors", "wheel-speed and inertial sensors, the reference-speed estimator (docs/sensors.md; absent: ideal)", [&] { describe(v, sc.sensors); });
  v.section("brakes", "the brake actuator: torque, or the hydraulic modulator (docs/brakes.md)", [&] { describe(v, sc.brakes); });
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

/// A scenario text parsed once, to load many variants of it (a sweep's runs) without
/// parsing it again: load() gives what load_scenario_text(text, file, overrides) gives,
/// the same scenario or the same ScenarioError message.
class ParsedScenario {
 public:
  ParsedScenario(std::string text, std::string file);
  Scenario load(const std::vector<Override>& overrides) const;
  /// load(), and keep what it did with the overrides' keys for known_valid(). Once a
  /// check_load() has succeeded, load() and check_load() of overrides that known_valid()
  /// accepts and that change no `controller` key give that scenario with the new numbers
  /// and its derived values recomputed (the same scenario a load gives; a sweep's run
  /// without a load, docs/campaigns.md).
  Scenario check_load(const std::vector<Override>& overrides) const;
  /// True where a load with these overrides is known to succeed: they differ from
  /// those of the last check_load() that succeeded (or the last known_valid() that was
  /// true) only in numbers of keys that one simple check decides (> 0, >= 0, a range;
  /// no rule of their section), each passing it, and the rules across sections pass
  /// on the scenario with the new numbers. False: not known (load() to know; its
  /// message). A sweep's check of a run that changes only numbers (docs/campaigns.md).
  bool known_valid(const std::vector<Override>& overrides) const;
  const std::string& text() const;
  const std::string& file() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace tl
