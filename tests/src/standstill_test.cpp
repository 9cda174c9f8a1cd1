// Standstill (docs/model.md, "Standstill"; issue 11 section 6): every plant stops in
// finite time at exactly zero speed and stays there, no state passes through subnormal
// numbers on the way, the coast-down before the stop keeps the closed-form deceleration,
// and what can move the car at rest (a drive torque, a grade beyond what the rolling
// resistance holds, a released brake on a grade) still does.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "fixtures.hpp"

namespace tl {
namespace {

constexpr double kDt = 0.001;

const std::string kQuarterCar = test::quarter_car_yaml("3");

std::string car_yaml(const std::string& extra) {
  return test::sedan_yaml("driver: {brake_pedal: 0}\nsim: {duration: 5}\n" + extra);
}

Scenario load(const std::string& text, const std::vector<std::string>& sets) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  return load_scenario_text(text, "standstill.yaml", ov);
}

bool subnormal(double x) { return std::fpclassify(x) == FP_SUBNORMAL; }

// Every number the plant reports: speeds, rates, forces, slips, positions.
bool any_subnormal(const PlantState& s) {
  for (double x : {s.x, s.y, s.z, s.v, s.vy, s.a, s.ax, s.ay, s.yaw, s.yaw_rate, s.pitch, s.roll, s.air_drag})
    if (subnormal(x)) return true;
  for (const WheelState& w : s.wheels) {
    for (double x : {w.omega, w.spin_angle, w.speed, w.ground_speed, w.slip, w.transient_slip, w.fx, w.fz, w.brake_torque,
                     w.rolling_resistance, w.fy, w.slip_angle, w.suspension, w.joint_drift})
      if (subnormal(x)) return true;
    for (double x : w.position)
      if (subnormal(x)) return true;
  }
  return false;
}

bool exactly_at_rest(const PlantState& s) {
  if (s.v != 0.0 || s.vy != 0.0 || s.yaw_rate != 0.0) return false;
  for (const WheelState& w : s.wheels)
    if (w.omega != 0.0 || w.ground_speed != 0.0) return false;
  return true;
}

void step(Plant& p, const std::vector<WheelActuation>& acts) { p.step(acts, 0.0, kDt); }

struct Coast {
  double t_stop = -1.0;  // first time the plant is exactly at rest, s
  bool stayed = true;    // exactly at rest at every step after t_stop, at the same place
  bool subnormal = false;
  int checked_decel = 0;
  double worst_decel_error = 0.0;  // relative, where v > 0.2 m/s
};

// The quarter car rolling with r w = v: I dw/dt = -r F_rr - r F_x, M dv/dt = F_x - k F_rr - F_air
// (k = 1 the paper's form, 0 the moment form) give dv/dt = -((1 + k) F_rr + F_air) / (M + I / r^2).
double qc_rolling_accel(double v, double k) {
  const double fz = 400.0 * 9.81, frr = (0.01 + 6.5e-6 * v * v) * fz;
  return -((1.0 + k) * frr + 0.3 * v * v) / (400.0 + 1.3 / 0.09);
}

Coast coast(Plant& p, double seconds, std::size_t wheels, double k_form, bool check_decel) {
  Coast c;
  const std::vector<WheelActuation> acts(wheels);
  double x_rest = 0.0;
  const int n = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < n; ++i) {
    step(p, acts);
    const PlantState& s = p.state();
    if (any_subnormal(s)) c.subnormal = true;
    if (check_decel && s.v > 0.2 && s.t > 1.0) {  // past the start's transient, above the low-speed range
      const double v = s.v - 0.5 * s.a * kDt;      // mid-step
      const double e = std::abs(s.a - qc_rolling_accel(v, k_form)) / std::abs(qc_rolling_accel(v, k_form));
      c.worst_decel_error = std::max(c.worst_decel_error, e);
      ++c.checked_decel;
    }
    if (c.t_stop < 0.0) {
      if (exactly_at_rest(s)) {
        c.t_stop = s.t;
        x_rest = s.x;
      }
    } else if (!exactly_at_rest(s) || s.x != x_rest) {
      c.stayed = false;
    }
  }
  return c;
}

// The coast's closed form: from v0 to rr_speed = 0.05 m/s on qc_rolling_accel (RK4), then
// below rr_speed the faded rolling resistance (1 + k) c1 F_z v / rr_speed, a first-order
// decay of time constant tau = (M + I/r^2) rr_speed / ((1 + k) c1 F_z), down to the
// standstill band c1 g dt.
double qc_stop_time(double v0, double k) {
  double v = v0, t = 0.0;
  const double h = 1e-3;
  while (v > 0.05) {
    const double k1 = qc_rolling_accel(v, k), k2 = qc_rolling_accel(v + 0.5 * h * k1, k), k3 = qc_rolling_accel(v + 0.5 * h * k2, k),
                 k4 = qc_rolling_accel(v + h * k3, k);
    v += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
    t += h;
  }
  const double tau = (400.0 + 1.3 / 0.09) * 0.05 / ((1.0 + k) * 0.01 * 400.0 * 9.81);
  return t + tau * std::log(0.05 / (0.01 * 9.81 * kDt));
}

TEST(Standstill, QuarterCarCoastDownStopsExactlyAndStays) {
  for (const char* plant : {"reference", "bullet", "bullet_hinge"}) {
    for (const char* form : {"paper", "moment"}) {
      const double k = std::string(form) == "paper" ? 1.0 : 0.0;
      const Scenario sc = load(kQuarterCar, {std::string("sim.plant=") + plant, std::string("vehicle.rolling_resistance.form=") + form});
      auto p = make_plant(sc);
      const Coast c = coast(*p, 60.0, 1, k, true);
      const std::string what = std::string(plant) + " " + form;
      ASSERT_GT(c.t_stop, 0.0) << what << ": never exactly at rest";
      // The stop time is the closed form's (the patch's lag behind the rolling wheel and
      // the drag below 0.05 m/s change it by far less than 1 %).
      const double t_cf = qc_stop_time(3.0, k);
      EXPECT_NEAR(c.t_stop, t_cf, 0.01 * t_cf) << what;
      EXPECT_LT(c.t_stop, 40.0) << what << ": at least 20 s at rest checked";
      EXPECT_TRUE(c.stayed) << what << ": left the rest it reached at " << c.t_stop << " s";
      EXPECT_FALSE(c.subnormal) << what;
      // Before the stop the deceleration is the closed form's (1 %: the tire's slip and the
      // patch's transient are a small share of it).
      EXPECT_GT(c.checked_decel, 5000) << what;
      EXPECT_LT(c.worst_decel_error, 0.01) << what;
    }
  }
}

TEST(Standstill, QuarterCarDrivenFromRestStartsAgain) {
  for (const char* plant : {"reference", "bullet", "bullet_hinge"}) {
    const Scenario sc = load(kQuarterCar, {std::string("sim.plant=") + plant, "initial.speed=0.5"});
    auto p = make_plant(sc);
    const Coast c = coast(*p, 10.0, 1, 1.0, false);
    ASSERT_GT(c.t_stop, 0.0) << plant;
    ASSERT_TRUE(exactly_at_rest(p->state())) << plant;
    // 100 N m: the car accelerates at (T / r - 2 F_rr) / (M + I / r^2) = 0.61 m/s^2 from rest.
    const std::vector<WheelActuation> drive{{0.0, 100.0}};
    for (int i = 0; i < 1000; ++i) step(*p, drive);
    const double expected = (100.0 / 0.3 - 2.0 * 0.01 * 400.0 * 9.81) / (400.0 + 1.3 / 0.09);
    EXPECT_NEAR(p->state().v, expected * 1.0, 0.05 * expected) << plant;
    EXPECT_GT(p->state().wheels[0].omega, 0.0) << plant;
  }
}

TEST(Standstill, QuarterCarBrakedStopEndsExactlyAtRest) {
  for (const char* plant : {"reference", "bullet", "bullet_hinge"}) {
    const Scenario sc = load(kQuarterCar, {std::string("sim.plant=") + plant, "initial.speed=10"});
    auto p = make_plant(sc);
    const std::vector<WheelActuation> brake{{3000.0, 0.0}};
    bool sub = false;
    double t_stop = -1.0, x_rest = 0.0;
    bool stayed = true;
    for (int i = 0; i < 20000; ++i) {
      step(*p, brake);
      const PlantState& s = p->state();
      sub = sub || any_subnormal(s);
      if (t_stop < 0.0 && exactly_at_rest(s)) {
        t_stop = s.t;
        x_rest = s.x;
      } else if (t_stop >= 0.0 && (!exactly_at_rest(s) || s.x != x_rest)) {
        stayed = false;
      }
    }
    // Locked from 10 m/s at about 6 m/s^2 the car stops in under 2 s; the rock back on the
    // patch spring and the rolling resistance's fade below 0.05 m/s settle within seconds.
    EXPECT_GT(t_stop, 1.0) << plant;
    EXPECT_LT(t_stop, 10.0) << plant;
    EXPECT_TRUE(stayed) << plant;
    EXPECT_FALSE(sub) << plant;
  }
}

TEST(Standstill, CarCoastDownStopsExactlyAndStays) {
  for (const char* joint : {"lean", "generic6dof"}) {
    const Scenario sc = load(car_yaml("road: {mu: 1.0}\ninitial: {speed: 3}\n"), {std::string("vehicle.wheel_joint=") + joint});
    auto p = make_plant(sc);
    const Coast c = coast(*p, 60.0, 4, 0.0, false);
    ASSERT_GT(c.t_stop, 0.0) << joint << ": never exactly at rest";
    EXPECT_LT(c.t_stop, 40.0) << joint;
    EXPECT_TRUE(c.stayed) << joint;
    EXPECT_FALSE(c.subnormal) << joint;
  }
}

// The car on a grade (road.grade along +x). From rest with the brakes held it stays; a
// free-rolling car stays where the grade is below c1 (the rolling resistance c1 F_z
// holds m g sin(theta) ~ m g theta at rest) and rolls back where it is above.
// A plant reads its scenario for its whole life: the scenario is kept with it (declared
// first, so it is destroyed last).
struct CarOnGrade {
  std::unique_ptr<Scenario> sc;
  std::unique_ptr<Plant> plant;
  Plant& operator*() { return *plant; }
  Plant* operator->() { return plant.get(); }
};

CarOnGrade car_on(double grade, double speed) {
  auto sc = std::make_unique<Scenario>(load(car_yaml("road: {mu: 1.0, grade: " + std::to_string(grade) +
                                                     "}\ninitial: {speed: " + std::to_string(speed) + "}\n"),
                                            {}));
  auto plant = make_plant(*sc);
  return {std::move(sc), std::move(plant)};
}

double run_car(Plant& p, double seconds, double brake, double drive_rear, bool* sub = nullptr) {
  std::vector<WheelActuation> acts(4);
  for (auto& a : acts) a.brake_torque = brake;
  acts[2].drive_torque = acts[3].drive_torque = drive_rear;
  const int n = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < n; ++i) {
    step(p, acts);
    if (sub && any_subnormal(p.state())) *sub = true;
  }
  return p.state().v;
}

TEST(Standstill, CarHeldByItsBrakesOnAGradeStaysExactly) {
  auto p = car_on(0.10, 0.0);
  bool sub = false;
  run_car(*p, 8.0, 2000.0, 0.0, &sub);
  ASSERT_TRUE(exactly_at_rest(p->state())) << "v " << p->state().v;
  const double x = p->state().x, z = p->state().z;
  run_car(*p, 10.0, 2000.0, 0.0, &sub);
  EXPECT_TRUE(exactly_at_rest(p->state()));
  EXPECT_EQ(p->state().x, x);
  EXPECT_EQ(p->state().z, z);
  EXPECT_FALSE(sub);
}

TEST(Standstill, FreeCarRollsBackOnAGradeAboveTheRollingResistance) {
  // 5 % > c1 = 1 %: a = -g (sin - c1 cos) / (1 + 4 I / (m r^2)) ~ -0.38 m/s^2 at first.
  auto p = car_on(0.05, 0.0);
  const double v = run_car(*p, 3.0, 0.0, 0.0);
  EXPECT_LT(v, -0.5);
  EXPECT_GT(v, -1.5);
}

TEST(Standstill, FreeCarStaysOnAGradeBelowTheRollingResistance) {
  // 0.5 % < c1 = 1 %: the rolling resistance holds the car where it stands.
  auto p = car_on(0.005, 0.0);
  run_car(*p, 3.0, 0.0, 0.0);
  const double x = p->state().x;
  run_car(*p, 5.0, 0.0, 0.0);
  EXPECT_TRUE(exactly_at_rest(p->state()));
  EXPECT_EQ(p->state().x, x);
}

TEST(Standstill, CarBrakedToRestOnAGradeRollsBackWhenReleased) {
  // Uphill from 5 m/s, braked to rest and held, then the brakes released: it rolls back.
  auto p = car_on(0.10, 5.0);
  run_car(*p, 8.0, 2000.0, 0.0);
  ASSERT_TRUE(exactly_at_rest(p->state())) << "v " << p->state().v;
  const double v = run_car(*p, 2.0, 0.0, 0.0);
  // a ~ -g (0.0995 - 0.01) / 1.04 = -0.85 m/s^2 from rest (the brake's lag adds little).
  EXPECT_LT(v, -1.0);
}

TEST(Standstill, CarDrivenFromRestStartsAgain) {
  auto p = car_on(0.0, 0.0);
  run_car(*p, 2.0, 0.0, 0.0);
  ASSERT_TRUE(exactly_at_rest(p->state()));
  // 2 x 300 N m on the rear axle: a = (600 / r - c1 m g) / (m + 4 I / r^2) ~ 1.3 m/s^2.
  const double v = run_car(*p, 1.0, 0.0, 300.0);
  EXPECT_GT(v, 0.8);
  EXPECT_LT(v, 2.0);
}

}  // namespace
}  // namespace tl
