// A scenario file, loaded and validated. Every key is documented with its unit
// in docs/scenarios.md. Loading either returns a complete, checked Scenario or
// throws ScenarioError naming FILE:LINE:COL (or the --set override) and what
// was expected; nothing is half-loaded.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tractionlab/controllers/adaptive_smc.hpp"
#include "tractionlab/controllers/bang_bang.hpp"
#include "tractionlab/controllers/rule_based.hpp"
#include "tractionlab/scenario/road.hpp"
#include "tractionlab/scenario/schedule.hpp"
#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/lateral.hpp"
#include "tractionlab/tire/magic_formula.hpp"
#include "tractionlab/tire/transient.hpp"

namespace tl {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One axle's suspension (per wheel, along the chassis z axis).
struct SuspensionSpec {
  double stiffness = 26000.0;  ///< spring rate, N/m
  double damping = 2000.0;     ///< N s/m
  double travel_bump = 0.08;   ///< allowed compression from the static position, m
  double travel_rebound = 0.10;///< allowed extension from the static position, m
  double anti_roll = 0.0;      ///< anti-roll bar rate, N/m of left-right travel difference
};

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
  std::string driveline = "fwd";    ///< fwd | rwd | awd
  double awd_front_share = 0.5;     ///< awd: share of the engine torque to the front axle, 1
  Schedule engine_torque = Schedule::constant(2500.0);  ///< total torque to the driven wheels at full throttle against speed, N m (x: m/s)
  double steering_ratio = 16.0;     ///< steering-wheel angle / road-wheel angle, 1
  std::string wheel_joint = "lean";  ///< lean (4 rows, bullet_car.cpp) | generic6dof (btGeneric6DofSpring2Constraint)
  double max_steer = 0.6;           ///< road-wheel steer limit, rad
};

struct VehicleSpec {
  std::string model = "quarter_car";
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

struct TireSpec {
  tire::LongitudinalParams lon{};
  tire::TransientParams transient{};
  bool damping_auto = true;  ///< low_speed_damping: auto = critical damping of the standstill patch spring
  // The car's lateral and combined-slip tire (docs/model.md).
  tire::LateralParams lat{};
  tire::CombinedParams combined{};
  double lateral_relaxation_length = 0.3;  ///< sigma_y, m
};

struct DriverSpec {
  Schedule brake_torque = Schedule::constant(0.0);  ///< quarter car: N m, magnitude, piecewise linear in t
  Schedule drive_torque = Schedule::constant(0.0);  ///< quarter car: N m, positive forward, piecewise linear in t
  Schedule brake_pedal = Schedule::constant(0.0);   ///< car: 0..1, piecewise linear in t
  Schedule throttle = Schedule::constant(0.0);      ///< car: 0..1, piecewise linear in t
  Schedule steering = Schedule::constant(0.0);      ///< car: steering-wheel angle, deg, positive left, piecewise linear in t
  std::string steering_mode = "open_loop";          ///< open_loop | hold_heading | line | circle
  double line_y = 0.0;           ///< line: the lateral position to hold, m
  double circle_radius = 40.0;   ///< circle: m
  bool circle_left = true;       ///< circle: turning left (centre at +y)
  double gain_heading = 1.0;     ///< closed loop: road-wheel rad per rad of heading error
  double gain_lateral = 0.5;     ///< closed loop: Stanley gain on the lateral error, 1/s (atan(k e / v))
  double gain_yaw_rate = 0.1;    ///< closed loop: damping, rad per rad/s of yaw-rate error
};

struct ControllerSpec {
  std::string type = "none";        ///< none | adaptive_smc | bang_bang | rule_based
  ctrl::BangBangParams bang_bang{};
  ctrl::RuleBasedAbsParams rule_based{};
  ctrl::AdaptiveSmcParams smc{};    ///< its model is filled from the vehicle and tire
  double rate = 1000.0;             ///< control ticks per second, Hz
  std::string tcs_actuator = "brake";  ///< car: brake (TCS brakes the spinning wheel) | engine (TCS cuts the engine torque)
};

struct SimSpec {
  std::string plant = "bullet";     ///< bullet (one body, reduced coordinates) | bullet_hinge (two bodies, hinge) | ode
  double dt = 0.001;                ///< physics step, s
  double duration = 4.0;            ///< s
  double stop_speed = 0.1;          ///< m/s: the run ends below it (after run_after_stop)
  double run_after_stop = 0.0;      ///< keep simulating this long after the stop, s
  std::optional<int> solver_iterations;  ///< Bullet's sequential-impulse iterations a step; empty: 5 for the car, 10 for bullet_hinge
  std::optional<double> output_rate;  ///< CSV rows per second, Hz; empty: every physics step
};

struct MetricsSpec {
  double slip_band = 0.03;    ///< |s - s_ref| counted as on target, 1
  double settle_time = 0.2;   ///< ignored after each activation, s
  std::optional<double> window_from, window_to;  ///< window_decel_mps2 over [from, to], s
  double rest_settle = 0.5;   ///< the at-rest metrics start this long after the stop, s
  bool adhesion_utilisation = false;  ///< also compute k_m and epsilon (ECE R13-H; extra runs without ABS)
};

struct RenderSpec {
  bool enabled = false;       ///< a `render:` section was given
  double fps = 30.0;          ///< frames per simulated second
  int width = 1280;           ///< px
  int height = 720;           ///< px
  std::string camera = "side";  ///< chase | side | top | trackside
  bool hud = true;
};

struct Expectation {
  std::string metric;
  std::optional<double> min, max;
  std::string where;  ///< FILE:LINE:COL of the entry, for messages
};

struct Scenario {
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
