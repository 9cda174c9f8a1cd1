// The quarter car's force element and friction brake, and the Bullet plant
// against analytic cases and against the reference ODE plant.
#include "tractionlab/plant/force_element.hpp"
#include "tractionlab/plant/quarter_car.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "fixtures.hpp"

namespace tl {
namespace {

const std::string kBase = test::quarter_car_yaml("20");

void step1(Plant& p, WheelActuation a) {
  const WheelActuation acts[] = {a};
  p.step(acts, 0.0, 0.001);
}

Scenario scenario(const std::vector<std::string>& sets) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  return load_scenario_text(kBase, "qc.yaml", ov);
}

TEST(FrictionBrake, HoldsWithinCapacityAndNeverReverses) {
  // A wheel at 2 rad/s, I = 1, dt = 1 ms: stopping it this step needs 2000 N m.
  EXPECT_DOUBLE_EQ(brake_friction_torque(2.0, 0.0, 1.0, 5000.0, 0.001), -2000.0);
  EXPECT_DOUBLE_EQ(brake_friction_torque(2.0, 0.0, 1.0, 500.0, 0.001), -500.0);  // slips at capacity
  EXPECT_DOUBLE_EQ(brake_friction_torque(0.0, 300.0, 1.0, 500.0, 0.001), -300.0); // holds against a torque
  EXPECT_DOUBLE_EQ(brake_friction_torque(0.0, 800.0, 1.0, 500.0, 0.001), -500.0);
  EXPECT_DOUBLE_EQ(brake_friction_torque(-2.0, 0.0, 1.0, 5000.0, 0.001), 2000.0); // opposes rotation either way
  EXPECT_DOUBLE_EQ(brake_friction_torque(3.0, 0.0, 1.0, 0.0, 0.001), 0.0);
  // Whatever the capacity, the spin never crosses zero under the brake alone.
  for (double cap : {10.0, 1e3, 1e6}) {
    const double w = 0.5;
    const double after = w + 0.001 * brake_friction_torque(w, 0.0, 1.0, cap, 0.001) / 1.0;
    EXPECT_GE(after, 0.0) << cap;
  }
}

TEST(KinematicSlip, PaperDefinition) {
  EXPECT_DOUBLE_EQ(kinematic_slip(20.0, 17.0), 0.15);    // braking: (v - r w) / v
  EXPECT_DOUBLE_EQ(kinematic_slip(9.0, 10.0), -0.1);     // traction: (v - r w) / (r w)
  EXPECT_DOUBLE_EQ(kinematic_slip(20.0, 0.0), 1.0);      // locked
  EXPECT_DOUBLE_EQ(kinematic_slip(0.0, 0.0), 0.0);       // at rest
}

// Locked wheel on constant mu: M dv/dt = -(mu F(1) + F_rr + F_air), the paper's eq. (2).
void check_locked_decel(const std::string& plant) {
  const Scenario sc = scenario({"sim.plant=" + plant, "driver.brake_torque=5000"});
  auto p = make_plant(sc);
  const QuarterCarParams qp = quarter_car_params(sc);
  int checked = 0;
  for (int i = 0; i < 3000 && p->state().v > 3.0; ++i) {
    step1(*p, {5000.0, 0.0});
    const PlantState& s = p->state();
    if (s.t < 0.3) continue;  // lock-up and tire relaxation
    ASSERT_LT(std::abs(s.wheels[0].omega), 1e-12) << "the brake must hold the wheel at t = " << s.t;
    const double v = s.v - 0.5 * s.a * 0.001;  // mid-step speed
    const double fz = qp.mass * qp.gravity;
    const double expected =
        -(0.8 * tire::mf_direct(qp.tire.direct, 1.0) * fz + (qp.c1 + qp.c2 * v * v) * fz + qp.air_drag * v * v) / qp.mass;
    EXPECT_NEAR(s.a, expected, 2e-3 * std::abs(expected)) << plant << " t = " << s.t;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(QuarterCar, LockedWheelDecelerationMatchesTheAnalyticValueOde) { check_locked_decel("ode"); }
TEST(QuarterCar, LockedWheelDecelerationMatchesTheAnalyticValueBullet) { check_locked_decel("bullet"); }
TEST(QuarterCar, LockedWheelDecelerationMatchesTheAnalyticValueBulletHinge) { check_locked_decel("bullet_hinge"); }

// Below low_speed_velocity (2 m/s) a locked wheel still slides at F(1): the same
// analytic deceleration down to 5 cm/s (where the rolling resistance and drag begin to
// fade). The defect: the patch's adhesion bound and the low-speed damping (capped at
// the peak) gave the peak mu F_z, 7.95 against 7.28 m/s^2 here.
TEST(QuarterCar, LockedWheelSlidesAtTheLockedWheelForceBelowTheLowSpeed) {
  for (const char* plant : {"ode", "bullet"}) {
    const Scenario sc = scenario({std::string("sim.plant=") + plant, "driver.brake_torque=5000", "initial.speed=3"});
    auto p = make_plant(sc);
    const QuarterCarParams qp = quarter_car_params(sc);
    ASSERT_EQ(qp.transient.v_low, 2.0);
    ASSERT_GT(qp.transient.damping, 0.0);  // auto: the damping is on
    int checked = 0;
    for (int i = 0; i < 3000 && p->state().v > 0.06; ++i) {
      step1(*p, {5000.0, 0.0});
      const PlantState& s = p->state();
      if (s.v > 1.9 || s.t < 0.05) continue;
      ASSERT_LT(std::abs(s.wheels[0].omega), 1e-12) << plant << " t = " << s.t;
      const double v = s.v - 0.5 * s.a * 0.001;
      const double fz = qp.mass * qp.gravity;
      const double expected =
          -(0.8 * tire::mf_direct(qp.tire.direct, 1.0) * fz + (qp.c1 + qp.c2 * v * v) * fz + qp.air_drag * v * v) / qp.mass;
      EXPECT_NEAR(s.a, expected, 2e-3 * std::abs(expected)) << plant << " v = " << v;
      ++checked;
    }
    EXPECT_GT(checked, 200) << plant;
  }
}

TEST(QuarterCar, BulletStaticLoadIsMgAndNothingMovesAtRest) {
  const Scenario sc = scenario({"initial.speed=0"});
  auto p = make_plant(sc);
  for (int i = 0; i < 2000; ++i) step1(*p, {0.0, 0.0});
  const PlantState& s = p->state();
  EXPECT_NEAR(s.wheels[0].fz, 400.0 * 9.81, 1e-3 * 400.0 * 9.81);
  EXPECT_LT(std::abs(s.v), 1e-6);
  EXPECT_LT(std::abs(s.x), 1e-6);
  EXPECT_LT(std::abs(s.wheels[0].omega), 1e-6);
}

// Rolling with r w = v: I dw/dt = T - r F_rr - r F_x and M dv/dt = F_x - k F_rr - F_air
// (k = 1 for the paper's form, 0 for the moment form) give
// dv/dt = (T / r - (1 + k) F_rr - F_air) / (M + I / r^2).
double rolling_accel(double T, double v, double k) {
  const double fz = 400.0 * 9.81;
  const double frr = (0.01 + 6.5e-6 * v * v) * fz;
  return (T / 0.3 - (1.0 + k) * frr - 0.3 * v * v) / (400.0 + 1.3 / 0.09);
}

TEST(QuarterCar, FreeRollingWheelLosesRollingResistanceAndDrag) {
  for (const char* plant : {"ode", "bullet", "bullet_hinge"}) {
    for (const char* form : {"paper", "moment"}) {
      const Scenario sc = scenario({std::string("sim.plant=") + plant, std::string("vehicle.rolling_resistance.form=") + form});
      auto p = make_plant(sc);
      for (int i = 0; i < 1000; ++i) step1(*p, {0.0, 0.0});
      const PlantState& s = p->state();
      EXPECT_NEAR(s.wheels[0].slip, 0.0, 2e-3) << plant;  // the wheel rolls with the vehicle
      const double expected = rolling_accel(0.0, s.v, std::string(form) == "paper" ? 1.0 : 0.0);
      EXPECT_NEAR(s.a, expected, 0.01 * std::abs(expected)) << plant << " " << form;
    }
  }
}

TEST(QuarterCar, DriveTorqueAcceleratesThroughTheTire) {
  // Below the friction limit the tire carries the drive torque to the road.
  for (const char* plant : {"ode", "bullet", "bullet_hinge"}) {
    const Scenario sc = scenario({std::string("sim.plant=") + plant, "initial.speed=10"});
    auto p = make_plant(sc);
    for (int i = 0; i < 1000; ++i) step1(*p, {0.0, 600.0});
    const PlantState& s = p->state();
    const double expected = rolling_accel(600.0, s.v, 1.0);  // the wheel's spin-up takes I a / r^2
    EXPECT_NEAR(s.a, expected, 0.01 * expected) << plant;
    EXPECT_LT(s.wheels[0].slip, 0.0) << plant;  // driving slip is negative in the paper's convention
  }
}

}  // namespace
}  // namespace tl
