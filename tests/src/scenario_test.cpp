// Scenario loading: every bad input names FILE:LINE:COL and what was expected.
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/scenario/schema.hpp"
#include "load_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace tl {
namespace {

const std::string kGood = R"(name: t
vehicle:
  mass: 400
  wheel_inertia: 1.3
  wheel_radius: 0.3
tire: {model: magic_formula, B: 10, C: 1.9, D: 1.0, E: 0.97}
road:
  mu: 0.8
initial:
  speed: 24
driver:
  brake_torque: [[0, 0], [1.0, 2500]]
sim:
  duration: 2.0
)";

// The message of the ScenarioError that loading `text` throws ("" if none).
std::string error_of(const std::string& text, const std::vector<Override>& ov = {}) { return test::load_error(text, ov); }

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

TEST(Scenario, LoadsTheDocumentedDefaults) {
  const Scenario sc = load_scenario_text(kGood, "s.yaml");
  EXPECT_EQ(sc.name, "t");
  EXPECT_DOUBLE_EQ(sc.vehicle.mass, 400.0);
  EXPECT_DOUBLE_EQ(sc.initial_speed, 24.0);
  EXPECT_DOUBLE_EQ(sc.driver.brake_torque(0.5), 1250.0);  // piecewise linear
  EXPECT_DOUBLE_EQ(sc.road.mu(3.0, 100.0), 0.8);
  EXPECT_EQ(sc.sim.plant, PlantKind::Bullet);
  EXPECT_DOUBLE_EQ(sc.sim.dt, 0.001);
  EXPECT_EQ(sc.controller.type, ControllerType::None);
}

TEST(Scenario, TheShippedPaperScenarioLoads) {
  const Scenario sc = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/paper/elhadri-braking.yaml");
  EXPECT_EQ(sc.controller.type, ControllerType::AdaptiveSmc);
  EXPECT_DOUBLE_EQ(*sc.controller.smc.slip_ref_braking, 0.15);
  EXPECT_DOUBLE_EQ(*sc.controller.smc.active_from, 1.1);
  EXPECT_DOUBLE_EQ(sc.driver.brake_torque(1.25), 1250.0);
  EXPECT_DOUBLE_EQ(sc.road.mu(2.5, 0.0), 0.4);  // piecewise constant in time
}

TEST(Scenario, UnknownKeyIsATypoWithItsPosition) {
  const std::string e = error_of(replace(kGood, "  wheel_radius: 0.3", "  wheel_radious: 0.3"));
  EXPECT_EQ(e.rfind("s.yaml:5:3: unknown key 'wheel_radious' in 'vehicle'", 0), 0u) << e;
  EXPECT_NE(e.find("expected one of"), std::string::npos) << e;
}

TEST(Scenario, DuplicateKey) {
  const std::string e = error_of(replace(kGood, "  mass: 400\n", "  mass: 400\n  mass: 500\n"));
  EXPECT_EQ(e.rfind("s.yaml:4:3: duplicate key 'mass'", 0), 0u) << e;
}

TEST(Scenario, WrongType) {
  const std::string e = error_of(replace(kGood, "mass: 400", "mass: heavy"));
  EXPECT_EQ(e.rfind("s.yaml:3:9: 'vehicle.mass' must be a finite number, got 'heavy'", 0), 0u) << e;
  const std::string f = error_of(replace(kGood, "mass: 400", "mass: [400]"));
  EXPECT_EQ(f.rfind("s.yaml:3:9: 'vehicle.mass' must be a number", 0), 0u) << f;
}

TEST(Scenario, MissingRequiredKeyPointsAtItsParent) {
  const std::string e = error_of(replace(kGood, "  wheel_inertia: 1.3\n", ""));
  EXPECT_EQ(e.rfind("s.yaml:3:3: missing required key 'wheel_inertia' in 'vehicle'", 0), 0u) << e;
  const std::string f = error_of(replace(kGood, "name: t\n", ""));
  EXPECT_NE(f.find("missing required key 'name'"), std::string::npos) << f;
}

TEST(Scenario, OutOfRangeValues) {
  EXPECT_NE(error_of(replace(kGood, "mass: 400", "mass: 0")).find("s.yaml:3:9: 'vehicle.mass' must be > 0"), std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "mass: 400", "mass: -3")).find("must be > 0"), std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "mu: 0.8", "mu: 0")).find("s.yaml:8:7: 'road.mu' must be > 0"), std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "  duration: 2.0", "  duration: 2.0\n  dt: 0")).find("'sim.dt' must be > 0"), std::string::npos);
  const std::string ctl = kGood + "controller: {type: adaptive_smc, slip_ref: 1.2}\n";
  EXPECT_NE(error_of(ctl).find("s.yaml:15:44: 'controller.slip_ref' must lie in (-1, 1)"), std::string::npos) << error_of(ctl);
  EXPECT_NE(error_of(replace(kGood, "[1.0, 2500]", "[1.0, -5]")).find("'driver.brake_torque[1]' must be >= 0"), std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "[[0, 0], [1.0, 2500]]", "[[1, 0], [0.5, 2500]]")).find("strictly increasing"), std::string::npos);
}

TEST(Scenario, UnknownModelOrController) {
  const std::string e = error_of(replace(kGood, "model: magic_formula", "model: brush"));
  EXPECT_EQ(e.rfind("s.yaml:6:15: unknown tire.model 'brush' (expected one of: magic_formula, pacejka89, tir, table)", 0), 0u) << e;
  const std::string c = error_of(kGood + "controller: {type: pid}\n");
  EXPECT_EQ(c.rfind("s.yaml:15:20: unknown controller.type 'pid'", 0), 0u) << c;
  EXPECT_NE(error_of(kGood + "vehicle2: 1\n").find("unknown key 'vehicle2'"), std::string::npos);
}

TEST(Scenario, EmptyOrNotYaml) {
  EXPECT_EQ(error_of("").rfind("s.yaml:1:1: empty scenario", 0), 0u);
  EXPECT_EQ(error_of("# only a comment\n").rfind("s.yaml:1:1: empty scenario", 0), 0u);
  EXPECT_NE(error_of("name: [unclosed\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(error_of("just a string\n").find("must be a mapping"), std::string::npos);
  EXPECT_NE(error_of("- a\n- b\n").find("must be a mapping"), std::string::npos);
}

TEST(Scenario, UnknownMetricInExpect) {
  const std::string e = error_of(kGood + "expect:\n  stoping_distance_m: {max: 60}\n");
  EXPECT_EQ(e.rfind("s.yaml:16:3: unknown key 'stoping_distance_m' in 'expect'", 0), 0u) << e;
  EXPECT_NE(error_of(kGood + "expect:\n  max_slip: {}\n").find("needs min or max"), std::string::npos);
  EXPECT_NE(error_of(kGood + "expect:\n  max_slip: {min: 2, max: 1}\n").find("min > max"), std::string::npos);
}

TEST(Scenario, SolverIterationsAreAWholeNumber) {
  EXPECT_EQ(load_scenario_text(kGood, "s.yaml", {parse_override("sim.solver_iterations=7")}).sim.solver_iterations, 7);
  EXPECT_FALSE(load_scenario_text(kGood, "s.yaml").sim.solver_iterations.has_value());  // the plant's default
  for (const char* bad : {"2.5", "0", "-3", "1e9", "ten"}) {
    const std::string e = error_of(kGood, {parse_override(std::string("sim.solver_iterations=") + bad)});
    EXPECT_NE(e.find("sim.solver_iterations"), std::string::npos) << bad << ": " << e;
  }
}

TEST(Scenario, SetOverridesAnyKey) {
  const Scenario sc = load_scenario_text(kGood, "s.yaml",
                                         {parse_override("vehicle.mass=450"), parse_override("road.mu=[[0, 0.8], [1, 0.3]]"),
                                          parse_override("controller.type=adaptive_smc")});
  EXPECT_DOUBLE_EQ(sc.vehicle.mass, 450.0);
  EXPECT_DOUBLE_EQ(sc.road.mu(1.5, 0.0), 0.3);
  EXPECT_EQ(sc.controller.type, ControllerType::AdaptiveSmc);
  EXPECT_DOUBLE_EQ(sc.controller.smc.model.mass, 450.0);  // the controller's model follows the plant
}

TEST(Scenario, BadSetIsNamedAsSuch) {
  EXPECT_EQ(error_of(kGood, {parse_override("vehicle.mas=3")}).rfind("--set vehicle.mas=3: unknown key 'mas'", 0), 0u);
  EXPECT_EQ(error_of(kGood, {parse_override("road.mu=-1")}).rfind("--set road.mu=-1: 'road.mu' must be > 0", 0), 0u);
  EXPECT_THROW(parse_override("vehicle.mass"), ScenarioError);
  EXPECT_THROW(parse_override("=3"), ScenarioError);
}

TEST(Scenario, ControlRateMustDivideTheStep) {
  EXPECT_NE(error_of(kGood + "controller: {type: none, rate: 300}\n").find("whole number of physics steps"), std::string::npos);
  EXPECT_EQ(error_of(kGood + "controller: {type: none, rate: 250}\n"), "");
}

}  // namespace
}  // namespace tl

namespace tl {
namespace {

std::string paper_error(const std::vector<std::string>& sets) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  try {
    load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/paper/elhadri-braking.yaml", ov);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Schema, AHexFloatIsRefusedNotACrash) {
  EXPECT_EQ(paper_error({"controller.slip_ref=0x1p-3"}),
            "--set controller.slip_ref=0x1p-3: 'controller.slip_ref' must be a finite number, got '0x1p-3'");
  EXPECT_NE(paper_error({"road.mu=0x0.2p0"}).find("must be a finite number, got '0x0.2p0'"), std::string::npos);
}

TEST(Schema, AnotherControllersKeyNamesTheTypeItBelongsTo) {
  EXPECT_EQ(paper_error({"controller.type=bang_bang"}).rfind("", 0), 0u);
  const std::string e = paper_error({"controller.type=bang_bang", "controller.slip_ref=0.2"});
  // The paper scenario gives K: it belongs to adaptive_smc.
  EXPECT_NE(e.find("'controller.K' belongs to type adaptive_smc (expected hydraulic_lag, torque_rate, hold_band, rate_speed, latch_hand_back, speed_error, hold_speed, hold_fraction, hold_window for bang_bang)"),
            std::string::npos) << e;
  // type none accepts every law's keys, so that a controller is switched off by one override.
  EXPECT_EQ(paper_error({"controller.type=none"}), "");
}

TEST(Schema, ANameIsAnIdentifier) {
  EXPECT_NE(paper_error({"name=../../../ESCAPED"}).find("'name' contains '..'"), std::string::npos);
  EXPECT_NE(paper_error({"name=/abs"}).find("'name' contains a path separator"), std::string::npos);
  EXPECT_NE(paper_error({"name=''"}).find("'name' is empty"), std::string::npos);
}

TEST(Schema, OneDocumentPerFile) {
  const std::string e = error_of(kGood + "---\nname: [\n");
  EXPECT_NE(e.find("s.yaml:"), std::string::npos) << e;
  EXPECT_NE(error_of(kGood + "---\nname: other\n").find("a second YAML document"), std::string::npos);
}

TEST(Schema, RatesThatCannotBeHonouredAreRefused) {
  EXPECT_NE(paper_error({"controller.rate=1e-300"}).find("'controller.rate' is too low"), std::string::npos);
  EXPECT_NE(paper_error({"sim.output_rate=1e-300"}).find("'sim.output_rate' is too low"), std::string::npos);
  EXPECT_NE(paper_error({"render={fps: 1e9}"}).find("'render.fps' must be at most 1 / sim.dt"), std::string::npos);
  // The step count names the override that made it too large.
  EXPECT_EQ(paper_error({"sim.dt=1e-300"}).rfind("--set sim.dt=1e-300: ", 0), 0u);
}

TEST(Schema, AnOverridesErrorNamesTheOverride) {
  EXPECT_EQ(paper_error({"expect.nosuch.min=1"}).rfind("--set expect.nosuch.min=1: unknown key 'nosuch'", 0), 0u);
  EXPECT_EQ(paper_error({"a.=1"}).rfind("--set a.=1: empty key in path", 0), 0u);
}

TEST(Schema, ThePlantsOldNameIsAccepted) {
  const std::string f = std::string(TL_SOURCE_DIR) + "/scenarios/paper/elhadri-braking.yaml";
  EXPECT_EQ(load_scenario(f, {parse_override("sim.plant=ode")}).sim.plant, PlantKind::Reference);
  EXPECT_EQ(load_scenario(f, {parse_override("sim.plant=reference")}).sim.plant, PlantKind::Reference);
}

TEST(Schema, ASedanWithoutATireSectionIsACompleteCar) {
  const std::string f = std::string(TL_SOURCE_DIR) + "/scenarios/car/straight-dry-abs.yaml";
  const Scenario sc = load_scenario(f);
  EXPECT_TRUE(sc.car());
  EXPECT_DOUBLE_EQ(sc.vehicle.mass, 1500.0);
  EXPECT_DOUBLE_EQ(sc.tire.lon.direct.E, 0.9);
  EXPECT_DOUBLE_EQ(sc.tire.lat.direct.B, 12.0);
  EXPECT_EQ(sc.tire.lon.similarity, tire::Similarity::Pacejka);
  // A tire preset with one key overridden; a vehicle key over the preset.
  const Scenario t = load_scenario(f, {parse_override("tire={preset: sedan, E: 0.8}"), parse_override("vehicle.mass=1600")});
  EXPECT_DOUBLE_EQ(t.tire.lon.direct.E, 0.8);
  EXPECT_DOUBLE_EQ(t.tire.lon.direct.B, 10.0);
  EXPECT_DOUBLE_EQ(t.vehicle.mass, 1600.0);
  EXPECT_DOUBLE_EQ(t.vehicle.car.wheelbase, 2.7);
  try {
    load_scenario(f, {parse_override("vehicle.preset=coupe")});
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown vehicle.preset 'coupe' (expected one of: sedan, or a .yaml file)"), std::string::npos);
  }
}

TEST(Schema, ValidateChecksAScenarioBuiltInCode) {
  Scenario sc = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/paper/elhadri-braking.yaml");
  EXPECT_NO_THROW(validate(sc));
  sc.vehicle.mass = -1.0;
  EXPECT_THROW(validate(sc), ScenarioError);
  sc.vehicle.mass = 400.0;
  sc.controller.smc.mu_max = 0.01;
  EXPECT_THROW(validate(sc), ScenarioError);
  sc.controller.smc.mu_max = 1.2;
  sc.sim.dt = 0.1;
  EXPECT_THROW(validate(sc), ScenarioError);
}

// A plugin built in code: validate() refuses type plugin without a loaded library
// and a bad parameter name, as the loader would.
TEST(Schema, ValidateChecksAPluginBuiltInCode) {
  Scenario sc = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/paper/elhadri-braking.yaml");
  sc.controller.type = sc.controller_rear.type = ControllerType::Plugin;
  sc.controller.library = sc.controller_rear.library = "pi_slip";
  try {
    validate(sc);
    ADD_FAILURE() << "type plugin without a loaded library was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'controller.library': type plugin without a loaded library"), std::string::npos) << e.what();
  }
  sc.controller.type = sc.controller_rear.type = ControllerType::None;
  sc.controller.params["ok_name"] = "1";
  EXPECT_NO_THROW(validate(sc));
  sc.controller.params["9bad"] = "1";
  EXPECT_THROW(validate(sc), ScenarioError);
}

}  // namespace
}  // namespace tl

namespace tl {
namespace {

TEST(Hostile, ValuesBeyondAnyPhysicalScaleAreRefused) {
  for (const char* s : {"controller.K=1e308", "vehicle.mass=1e308", "road.mu=1e10", "controller.lambda=-1e300"})
    EXPECT_NE(paper_error({s}).find("must lie in [-1e9, 1e9]"), std::string::npos) << s;
}

TEST(Hostile, ACheckerboardCellIndexCannotOverflow) {
  const std::string f = std::string(TL_SOURCE_DIR) + "/scenarios/car/straight-dry-abs.yaml";
  try {
    load_scenario(f, {parse_override("road.areas=[{x: [0, 100], y: [-5, 5], checkerboard: {size: 5e-324, mu: [0.2, 1]}}]")});
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("is too small for its area"), std::string::npos) << e.what();
  }
  // Built in code, a tiny size still gives a parity, without undefined behaviour.
  Road r;
  FrictionArea a;
  a.kind = FrictionArea::Kind::Checkerboard;
  a.x0 = 0.0, a.x1 = 1e300, a.y0 = -1e300, a.y1 = 1e300, a.size = 1e-300, a.mu = 0.2, a.mu_b = 1.0;
  r.areas.push_back(a);
  const double mu = r.mu(0.0, 1e290, 1e290);
  EXPECT_TRUE(mu == 0.2 || mu == 1.0);
}

// Schedule's cursor call gives the plain call's double, bit for bit, whatever the cursor
// holds (stale, out of range, another schedule's), for x forwards, backwards, on and
// between breakpoints, before and after them, and for both kinds; the same for Road::mu.
TEST(Schedule, CursorGivesTheSameBits) {
  auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  const std::vector<std::vector<std::pair<double, double>>> sets = {
      {},
      {{0.0, 0.8}},
      {{0.0, 0.0}, {1.0, 0.0}, {1.5, 6000.0}, {4.0, 6000.0}},
      {{0.0, 0.8}, {2.0, 0.4}, {2.8, 1.0}},
      {{-1.0, -0.0}, {0.5, 3.0}, {0.75, -0.0}, {1.0, -2.5}, {3.0, 1e-300}, {7.0, 1e300}},
  };
  std::vector<double> xs;
  for (int k = -200; k <= 1000; ++k) xs.push_back(k * 0.0073);
  for (const auto& pts : sets)
    for (const auto& p : pts) {
      xs.push_back(p.first);
      xs.push_back(std::nextafter(p.first, -1e9));
      xs.push_back(std::nextafter(p.first, 1e9));
    }
  std::vector<double> order;  // a jumble: stride 389 through xs (coprime to its size or not, every x once per stride class)
  for (std::size_t k0 = 0; k0 < 389; ++k0)
    for (std::size_t k = k0; k < xs.size(); k += 389) order.push_back(xs[k]);
  std::vector<double> back(xs.rbegin(), xs.rend());
  long checked = 0;
  for (const Schedule::Kind kind : {Schedule::Kind::Linear, Schedule::Kind::Constant})
    for (const auto& pts : sets) {
      const Schedule s{kind, pts};
      for (std::size_t start : {std::size_t{0}, std::size_t{1}, std::size_t{4}, std::size_t{99}})
        for (const auto* seq : {&xs, &order, &back}) {
          std::size_t cursor = start;
          for (double x : *seq) {
            ASSERT_EQ(bits(s(x, cursor)), bits(s(x))) << "x = " << x;
            ++checked;
          }
        }
      Road r;
      r.mu_time = s;
      std::size_t cursor = 0;
      for (double x : xs) ASSERT_EQ(bits(r.mu(x, 0.0, 0.0, cursor)), bits(r.mu(x, 0.0))) << "t = " << x;
      r.has_zones = true;
      r.mu_zones = s;
      for (double x : back) ASSERT_EQ(bits(r.mu(0.0, x, 0.0, cursor)), bits(r.mu(0.0, x))) << "x = " << x;
    }
  EXPECT_GT(checked, 50000);
}

}  // namespace
}  // namespace tl

