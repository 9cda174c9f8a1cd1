// The four-wheel car against statics, load transfer, the quarter car, and the
// behaviour a driver expects (steer left: yaw left; split mu: yaw to the grip).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tractionlab/plant/car_fleet.hpp"
#include "tractionlab/plant/plant.hpp"
#include "tractionlab/sim/simulation.hpp"
#include "fixtures.hpp"

namespace tl {
namespace {

// A sedan on a uniform road with the scenario library's tire; `extra` is appended.
std::string car_yaml(const std::string& extra) { return test::sedan_yaml(extra); }

Scenario load(const std::string& text, const std::vector<std::string>& sets = {}) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  return load_scenario_text(text, "car.yaml", ov);
}

RunResult run(const Scenario& sc) {
  Simulation sim(sc, nullptr);
  sim.run();
  return sim.result();
}

double metric(const RunResult& r, const std::string& name) {
  const auto& v = r.metrics.at(name);
  EXPECT_TRUE(v.has_value()) << name;
  return v.value_or(std::nan(""));
}

TEST(Car, AtRestTheLoadsAddUpToMgAndSplitAsTheCg) {
  const Scenario sc = load(car_yaml("road: {mu: 1.0}\ninitial: {speed: 0}\ndriver: {brake_pedal: 0}\nsim: {duration: 2}\n"));
  Simulation sim(sc, nullptr);
  sim.run();
  const auto& w = sim.state().wheels;
  ASSERT_EQ(w.size(), 4u);
  const double mg = 1500.0 * 9.81, sum = w[0].fz + w[1].fz + w[2].fz + w[3].fz;
  EXPECT_NEAR(sum, mg, 1e-3 * mg);
  const double front = (w[0].fz + w[1].fz) / sum;
  EXPECT_NEAR(front, 1.5 / 2.7, 0.01 * 1.5 / 2.7);  // b / L with a = 1.2 m, L = 2.7 m
  EXPECT_NEAR(w[0].fz, w[1].fz, 1e-6 * mg);          // left-right symmetric
  EXPECT_LT(std::abs(sim.state().v), 1e-6);
}

TEST(Car, SteadyBrakingTransfersMahOverL) {
  // A pedal below the lock limit, ABS off: steady deceleration a, then the front axle
  // gains Delta F = m a h / L over its static load (h = 0.55 m, L = 2.7 m). Averaged
  // over 1.5-2.5 s: the pedal step leaves a decaying pitch oscillation (1.3 Hz).
  // Pitch itself moves the sprung CG forward of the wheels (about 2 % more here),
  // which the textbook formula leaves out.
  const Scenario sc = load(car_yaml("road: {mu: 1.0}\ninitial: {speed: 25}\n"
                                    "driver: {brake_pedal: [[0, 0], [0.2, 0], [0.4, 0.25]]}\nsim: {duration: 3}\n"));
  Simulation sim(sc, nullptr);
  double transfer = 0.0, decel = 0.0;
  int n = 0;
  while (!sim.done()) {
    sim.step();
    if (sim.t() < 1.5 || sim.t() > 2.5) continue;
    const PlantState& s = sim.state();
    transfer += s.wheels[0].fz + s.wheels[1].fz - 1500.0 * 9.81 * 1.5 / 2.7;
    decel += -s.ax;
    ++n;
  }
  ASSERT_GT(n, 900);
  transfer /= n;
  decel /= n;
  const double expected = 1500.0 * decel * 0.55 / 2.7;
  ASSERT_GT(expected, 1000.0);  // a real transfer
  EXPECT_NEAR(transfer, expected, 0.05 * expected);
}

TEST(Car, SteeringLeftYawsLeftAndLoadsTheOutsideWheels) {
  const Scenario sc = load(car_yaml("road: {mu: 1.0}\ninitial: {speed: 20}\n"
                                    "driver: {steering: [[0, 0], [0.5, 0], [1.0, 40]]}\nsim: {duration: 3}\n"));
  Simulation sim(sc, nullptr);
  sim.run();
  const PlantState& s = sim.state();
  EXPECT_GT(s.yaw_rate, 0.1);  // left
  EXPECT_GT(s.ay, 2.0);        // toward the centre of the turn (left)
  EXPECT_GT(s.wheels[1].fz, s.wheels[0].fz);  // right (outside) front loaded more
  EXPECT_GT(s.wheels[3].fz, s.wheels[2].fz);
  // Steady state near the kinematic yaw rate v delta / L (a near-neutral car at 0.55 g).
  const double delta = 40.0 * M_PI / 180.0 / 16.0;
  EXPECT_NEAR(s.yaw_rate, s.v * delta / 2.7, 0.25 * s.v * delta / 2.7);
}

TEST(Car, SplitMuWithoutAbsYawsTowardTheHighFrictionSide) {
  // High friction on the right: yaw right (negative). Mirror the road: yaw left.
  const std::string base = car_yaml("initial: {speed_kmh: 100}\n"
                                    "driver: {brake_pedal: [[0, 0], [0.5, 0], [0.7, 1.0]], steering: 0}\n"
                                    "controller: {type: none}\nsim: {duration: 8, stop_speed: 0.5}\n");
  const RunResult right = run(load(base + "road: {mu: 1.0, areas: [{split: {left: 0.2, right: 1.0}}]}\n"));
  const RunResult left = run(load(base + "road: {mu: 1.0, areas: [{split: {left: 1.0, right: 0.2}}]}\n"));
  EXPECT_LT(metric(right, "final_heading_rad"), -0.2);
  EXPECT_GT(metric(left, "final_heading_rad"), 0.2);
  EXPECT_NEAR(metric(right, "final_heading_rad"), -metric(left, "final_heading_rad"),
              0.1 * std::abs(metric(right, "final_heading_rad")));
}

TEST(Car, AbsAndTheDriverKeepTheSplitMuStopStraight) {
  const Scenario abs = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/split-mu-abs-driver.yaml");
  const Scenario locked = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/split-mu-locked-open-loop.yaml");
  const RunResult a = run(abs), l = run(locked);
  EXPECT_LT(metric(a, "heading_change_rad"), 0.087);  // the scenario's bound, argued there
  EXPECT_GT(metric(l, "heading_change_rad"), 10.0 * metric(a, "heading_change_rad"));
}

TEST(Car, LockedCarDeceleratesAsTheQuarterCarPerUnitLoad) {
  // With every wheel locked each tire slides at mu F(1) F_zi whatever its load, so the
  // sum is mu F(1) m g: load transfer does not enter, and car and quarter car must
  // agree on the deceleration per unit load. Drag and rolling resistance are set to 0
  // (their shares per unit mass differ between the two).
  const RunResult car = run(load(car_yaml("road: {mu: 0.8}\ninitial: {speed: 25}\n"
                                          "driver: {brake_pedal: [[0, 0], [0.1, 1.0]]}\nsim: {duration: 6}\n"),
                                 {"vehicle.air_drag=0", "vehicle.rolling_resistance={c1: 0, c2: 0}"}));
  const RunResult qc = run(load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/locked/dry.yaml",
                                         {parse_override("road.mu=0.8"), parse_override("initial.speed=25"),
                                          parse_override("sim.duration=6"), parse_override("vehicle.air_drag=0"),
                                          parse_override("vehicle.rolling_resistance={c1: 0, c2: 0}"),
                                          parse_override("tire.E=0.9"), parse_override("expect={}")}));
  const double expected = 0.8 * 0.8011 * 9.81;  // mu F(1) g for B, C, D, E = 10, 1.9, 1, 0.9
  EXPECT_NEAR(metric(car, "mfdd_mps2"), expected, 0.01 * expected);
  EXPECT_NEAR(metric(qc, "mfdd_mps2"), expected, 0.01 * expected);
}

TEST(Car, AbsShortensTheDryStopAgainstLockedWheels) {
  const std::string dir = std::string(TL_SOURCE_DIR) + "/scenarios/car/";
  const RunResult abs = run(load_scenario(dir + "straight-dry-abs.yaml"));
  const RunResult locked = run(load_scenario(dir + "straight-dry-locked.yaml"));
  EXPECT_LT(metric(abs, "stopping_distance_m"), 0.9 * metric(locked, "stopping_distance_m"));
}

TEST(Car, TcsLaunchesFasterOnIceThanSpinningWheels) {
  const Scenario sc = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/tcs-launch-ice.yaml");
  Scenario off = sc;
  off.controller.type = off.controller_rear.type = ControllerType::None;
  off.expect.clear();
  const RunResult on = run(sc), spin = run(off);
  EXPECT_LT(metric(spin, "min_slip"), -0.5);  // without TCS the driven wheels spin up
  EXPECT_GT(metric(on, "min_slip"), -0.1);
  EXPECT_GT(metric(on, "final_speed_mps"), metric(spin, "final_speed_mps") + 1.0);
}

TEST(Car, TcsLaunchesFasterOnSplitMuThanSpinningWheels) {
  const Scenario sc = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/tcs-launch-split-mu.yaml");
  Scenario off = sc;
  off.controller.type = off.controller_rear.type = ControllerType::None;
  off.expect.clear();
  const RunResult on = run(sc), spin = run(off);
  EXPECT_LT(metric(spin, "min_slip"), -0.5);  // the ice wheel spins up behind the open differential
  EXPECT_GT(metric(on, "min_slip"), -0.3);
  EXPECT_GT(metric(on, "final_speed_mps"), metric(spin, "final_speed_mps"));
}

TEST(Car, Deterministic) {
  const Scenario sc = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/turn-brake-abs.yaml");
  std::ostringstream a, b;
  {
    Simulation s(sc, &a);
    s.run();
  }
  {
    Simulation s(sc, &b);
    s.run();
  }
  ASSERT_GT(a.str().size(), 100000u);
  EXPECT_EQ(a.str(), b.str());
}

TEST(Car, BadCarInputIsNamed) {
  auto err = [](const std::string& text) {
    try {
      load_scenario_text(text, "car.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ok = car_yaml("road: {mu: 1.0}\ninitial: {speed: 0}\ndriver: {brake_pedal: 0}\nsim: {duration: 1}\n");
  EXPECT_EQ(err(ok), "");
  EXPECT_NE(err(car_yaml("road: {mu: 1.0}\ninitial: {speed: 0}\ndriver: {brake_torque: 100}\nsim: {duration: 1}\n"))
                .find("unknown key 'brake_torque' in 'driver'"),
            std::string::npos);
  EXPECT_NE(err(car_yaml("road: {mu: 1.0}\ninitial: {speed: 0}\ndriver: {brake_pedal: 1.5}\nsim: {duration: 1}\n"))
                .find("must lie in [0, 1]"),
            std::string::npos);
  EXPECT_NE(err(car_yaml("road: {mu: 1.0, areas: [{x: [10, 5], mu: 0.3}]}\ninitial: {speed: 0}\ndriver: {brake_pedal: 0}\nsim: {duration: 1}\n"))
                .find("road.areas[0].x"),
            std::string::npos);
  std::string no_lat = ok;
  no_lat.replace(no_lat.find("  lateral:"), no_lat.find('\n', no_lat.find("  lateral:")) - no_lat.find("  lateral:") + 1, "");
  EXPECT_NE(err(no_lat).find("missing required key 'lateral' in 'tire'"), std::string::npos) << err(no_lat);
  // The quarter car's other plants are refused for the car, with the key's place.
  for (const char* plant : {"ode", "bullet_hinge"}) {
    const std::string e = err(car_yaml(std::string("road: {mu: 1.0}\ninitial: {speed: 0}\ndriver: {brake_pedal: 0}\nsim: {duration: 1, plant: ") +
                                       plant + "}\n"));
    EXPECT_NE(e.find("the car runs on bullet"), std::string::npos) << plant << ": " << e;
    EXPECT_NE(e.find("car.yaml:"), std::string::npos) << e;
  }
}

TEST(Car, CarsSharingAWorldDriveAsEachAlone) {
  // Three cars 4 m apart in one world, each with its own brake torques and steer
  // (one brakes straight, one brakes in a left turn, one drives on), against the
  // same cars each alone in its world. They share nothing but the world: the same
  // motion to rounding (the offset in y changes the last bits of positions).
  const Scenario sc = load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/straight-dry-abs.yaml");
  const int n = 3;
  CarFleet fleet(sc, n, 4.0);
  std::vector<std::unique_ptr<Plant>> alone;
  for (int i = 0; i < n; ++i) alone.push_back(make_plant(sc));
  const WheelActuation per_car[3][4] = {{{1200, 0}, {1200, 0}, {500, 0}, {500, 0}},
                                        {{900, 0}, {900, 0}, {400, 0}, {400, 0}},
                                        {{0, 0}, {0, 0}, {0, 150}, {0, 150}}};
  const double steer[3] = {0.0, 0.03, -0.01};
  std::vector<WheelActuation> act;
  for (const auto& c : per_car) act.insert(act.end(), std::begin(c), std::end(c));
  for (int k = 0; k < 1500; ++k) {
    fleet.step(act, steer, sc.sim.dt);
    for (int i = 0; i < n; ++i) alone[static_cast<std::size_t>(i)]->step(per_car[i], steer[i], sc.sim.dt);
  }
  for (int i = 0; i < n; ++i) {
    const PlantState& f = fleet.state(i);
    const PlantState& a = alone[static_cast<std::size_t>(i)]->state();
    EXPECT_NEAR(f.x, a.x, 1e-9 * (1.0 + std::abs(a.x))) << i;
    EXPECT_NEAR(f.y - 4.0 * i, a.y, 1e-9) << i;
    EXPECT_NEAR(f.v, a.v, 1e-9) << i;
    EXPECT_NEAR(f.yaw, a.yaw, 1e-9) << i;
    for (std::size_t w = 0; w < 4; ++w) EXPECT_NEAR(f.wheels[w].omega, a.wheels[w].omega, 1e-7) << i << " wheel " << w;
  }
  // And the three did different things.
  EXPECT_GT(std::abs(fleet.state(1).yaw), 0.05);
  EXPECT_GT(fleet.state(2).v, fleet.state(0).v + 5.0);
}

Scenario car_file(const std::string& name, const std::vector<std::string>& sets = {}) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  return load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/" + name, ov);
}

TEST(Car, LeanJointSolveIsConvergedAtItsDefaultIterations) {
  // The car's default (lean joint, 5 solver iterations) against the same joint
  // solved with 50 iterations, step by step over two open-loop manoeuvres: a locked
  // stop in a turn and ABS on split friction. A converged solve leaves only
  // rounding: a micrometre, a microradian, 1e-4 rad/s of wheel spin (a wheel-speed
  // sensor resolves ~0.1 rad/s) are far below anything a manoeuvre measures.
  for (const char* name : {"turn-brake-locked.yaml", "split-mu-abs-open-loop.yaml"}) {
    Simulation a(car_file(name), nullptr), b(car_file(name, {"sim.solver_iterations=50"}), nullptr);
    double dx = 0.0, dyaw = 0.0, dw = 0.0;
    while (!a.done() && !b.done()) {
      a.step();
      b.step();
      const PlantState &sa = a.state(), &sb = b.state();
      dx = std::max(dx, std::hypot(sa.x - sb.x, sa.y - sb.y));
      dyaw = std::max(dyaw, std::abs(sa.yaw - sb.yaw));
      for (std::size_t w = 0; w < 4; ++w) dw = std::max(dw, std::abs(sa.wheels[w].omega - sb.wheels[w].omega));
    }
    EXPECT_TRUE(a.done() && b.done()) << name;
    EXPECT_LT(dx, 1e-6) << name;
    EXPECT_LT(dyaw, 1e-6) << name;
    EXPECT_LT(dw, 1e-4) << name;
  }
}

TEST(Car, LeanJointAgreesWithTheSixDofJoint) {
  // The lean joint writes the 6-DOF joint's constraint as four rows; the two differ
  // in the rotation axes (Euler XZY against the axle-alignment form) and in the
  // anchor of the linear rows (mass-weighted against the wheel centre). Open loop
  // (no ABS or driver to amplify rounding), the stops must agree within two
  // physics steps of travel at the start, 2 x 27.8 m/s x 1 ms = 0.056 m, and the
  // heading within 0.01 rad; both keep the hubs on their suspension lines to well
  // under a millimetre (a fifteenth of the 15 mm static tire deflection).
  for (const char* name : {"straight-dry-locked.yaml", "turn-brake-locked.yaml"}) {
    const RunResult lean = run(car_file(name));
    const RunResult d6 = run(car_file(name, {"vehicle.wheel_joint=generic6dof"}));
    EXPECT_NEAR(metric(lean, "stopping_distance_m"), metric(d6, "stopping_distance_m"), 0.056) << name;
    EXPECT_NEAR(metric(lean, "final_heading_rad"), metric(d6, "final_heading_rad"), 0.01) << name;
    EXPECT_LT(metric(lean, "max_joint_drift_m"), 1e-3) << name;
    EXPECT_LT(metric(d6, "max_joint_drift_m"), 1e-3) << name;
  }
}

TEST(Car, TravelLimitsHoldTheWheelInBothJoints) {
  // Springs of 2 kN/m (a tenth of the sedan's) and hard braking from 20 m/s: the
  // load transfer, ~1.4 kN a wheel, would compress the front 0.7 m and extend the
  // rear as much; the joints must stop the front at the 0.08 m bump travel and the
  // rear at the 0.10 m rebound, within the few millimetres the solver's error
  // correction lets a limit row sink in one step.
  for (const char* joint : {"lean", "generic6dof"}) {
    const Scenario sc = load(car_yaml(std::string("road: {mu: 1.0}\ninitial: {speed: 20}\ndriver: {brake_pedal: 1}\nsim: {duration: 3}\n")),
                             {"vehicle.suspension.front.stiffness=2000", "vehicle.suspension.rear.stiffness=2000",
                              std::string("vehicle.wheel_joint=") + joint});
    Simulation sim(sc, nullptr);
    double bump = 0.0, rebound = 0.0;
    while (!sim.done()) {
      sim.step();
      for (std::size_t w = 0; w < 4; ++w) {
        bump = std::max(bump, sim.state().wheels[w].suspension);
        rebound = std::min(rebound, sim.state().wheels[w].suspension);
      }
    }
    EXPECT_GT(bump, 0.08 - 1e-3) << joint << ": the front reached the bump stop";
    EXPECT_LT(bump, 0.08 + 5e-3) << joint;
    EXPECT_LT(rebound, -0.10 + 1e-3) << joint << ": the rear reached full rebound";
    EXPECT_GT(rebound, -0.10 - 5e-3) << joint;
  }
}

// A coasting car (no pedal, no drag): each free-rolling wheel turns at the rolling
// radius r while the patch forces act at the loaded radius r_l (the hub height over
// the road), and so does the rolling resistance. The wheel's moment balance
// I a / r = -r_l (F_x + F_rr) gives F_x = -F_rr - I a / (r r_l): the tire carries the
// rolling resistance itself, not r / r_l of it (4-6 % more: the defect before).
TEST(Car, RollingResistanceMomentHasTheLoadedRadius) {
  const Scenario sc = load(car_yaml("road: {mu: 1.0}\ninitial: {speed: 20}\ndriver: {brake_pedal: 0}\nsim: {duration: 2}\n"),
                           {"vehicle.air_drag=0"});
  Simulation sim(sc, nullptr);
  sim.run();
  const PlantState& s = sim.state();
  const double I = sc.vehicle.wheel_inertia, r = sc.vehicle.wheel_radius;
  ASSERT_LT(s.a, 0.0);
  for (int i = 0; i < 4; ++i) {
    const WheelState& w = s.wheels[static_cast<std::size_t>(i)];
    const double r_l = w.position[2];  // hub height over the flat road z = 0
    ASSERT_LT(r_l, r) << i;            // the tire is compressed
    ASSERT_GT(w.rolling_resistance, 0.0) << i;
    const double expected = -w.rolling_resistance - I * (s.a / r) / r_l;
    EXPECT_NEAR(w.fx, expected, 0.01 * w.rolling_resistance) << "wheel " << i << " r/r_l " << r / r_l;
  }
}

}  // namespace
}  // namespace tl
