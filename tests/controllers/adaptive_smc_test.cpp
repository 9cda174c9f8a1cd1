// The adaptive sliding-mode law: its terms against the plant equations, the
// direction of its action and adaptation, its limits and activation.
#include "tractionlab/controllers/adaptive_smc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace tl::ctrl {
namespace {

AdaptiveSmcParams params(double model_error = 0.25) {
  AdaptiveSmcParams p;
  p.model.tire.direct = {10.0, 1.9, 1.0, 0.97, 0.0, 0.0};
  p.model.viscous_friction = 0.5;  // exercise every term
  p.model_error = model_error;
  p.slip_ref_braking = 0.15;
  p.slip_ref_traction = -0.1;
  return p;
}

// de_vs/dt of the paper's plant, eqs. (1)-(2) and (13), with a static tire on a
// road of friction mu, for wheel torque T (signed, negative braking).
double plant_evs_dot(const WheelModel& m, double mu, double v, double vw, double T, double s_d, bool braking) {
  const double r = m.wheel_radius, I = m.wheel_inertia, M = m.mass, g = m.gravity;
  const double w = vw / r;
  const double fz = M * g;
  const double s = (v - vw) / std::max(v, vw);
  const double fx = -mu / m.tire.mu0 * tire::nominal_force(m.tire, s, fz);
  const double frr = (m.c1 + m.c2 * v * v) * fz;
  const double fair = m.air_drag * v * v;
  const double vdot = (fx - frr - fair) / M;
  const double rwdot = r * (T - m.viscous_friction * w - r * frr - r * fx) / I;
  // v* = v when braking, r w when driving (eq. 11): d(v*)/dt follows it.
  return (vdot - rwdot) - s_d * (braking ? vdot : rwdot);
}

TEST(AdaptiveSmc, EstimatesAreOffByTheModelError) {
  AdaptiveSmc c(params(0.25));
  EXPECT_DOUBLE_EQ(c.estimated_model().mass, 500.0);
  EXPECT_DOUBLE_EQ(c.estimated_model().wheel_radius, 0.375);
  EXPECT_DOUBLE_EQ(c.estimated_model().wheel_inertia, 1.625);
  EXPECT_DOUBLE_EQ(c.state().mu_hat, std::sqrt(0.05 * 1.2));  // eq. (22)
}

TEST(AdaptiveSmc, BrakingTermsReproduceThePlantEquation15) {
  // With no model error, pi_hat + mu phi_hat - b_hat u is exactly de_vs/dt of the plant.
  AdaptiveSmc c(params(0.0));
  const double mu = 0.7, v = 20.0, vw = 16.0, s_d = 0.15;
  for (double brake : {500.0, 2500.0}) {
    WheelMeasurement m{0.0, v, vw, brake, 0.0};
    const SmcTerms t = c.terms(m, Phase::Braking, s_d);
    EXPECT_NEAR(t.x, (v - vw) - s_d * v, 1e-12);
    for (double u : {-800.0, 0.0, 1200.0}) {
      const double T = -brake + u;  // T = T_b + u
      EXPECT_NEAR(t.pi_hat + mu * t.phi_hat - t.b_hat * u, plant_evs_dot(c.estimated_model(), mu, v, vw, T, s_d, true),
                  1e-9);
    }
    EXPECT_NEAR(t.K20, 0.0, 1e-9);  // exact model: eq. (20) asks for no margin
  }
}

TEST(AdaptiveSmc, TractionTermsReproduceThePlantEquation17) {
  AdaptiveSmc c(params(0.0));
  const double mu = 0.3, v = 5.0, vw = 6.0, s_d = -0.1;
  WheelMeasurement m{0.0, v, vw, 0.0, 800.0};
  const SmcTerms t = c.terms(m, Phase::Traction, s_d);
  EXPECT_NEAR(t.x, (v - vw) - s_d * vw, 1e-12);
  for (double u : {0.0, 300.0, 900.0}) {
    EXPECT_NEAR(t.pi_hat + mu * t.phi_hat - t.b_hat * u, plant_evs_dot(c.estimated_model(), mu, v, vw, u, s_d, false),
                1e-9);
  }
}

TEST(AdaptiveSmc, Equation20GainGrowsWithTheModelError) {
  WheelMeasurement m{0.0, 20.0, 16.0, 2000.0, 0.0};
  double last = 0.0;
  for (double e : {0.05, 0.25, 0.5}) {
    AdaptiveSmc c(params(e));
    const SmcTerms t = c.terms(m, Phase::Braking, 0.15);
    EXPECT_GT(t.Pi, 0.0);
    EXPECT_GT(t.Phi, 0.0);
    EXPECT_NEAR(t.beta_b, (1.0 + e) * (1.0 + e), 1e-12);
    EXPECT_GT(t.K20, last);
    last = t.K20;
  }
}

TEST(AdaptiveSmc, ReleasesTheBrakeWhenSlipIsTooHighAndAddsItWhenTooLow) {
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;  // no filter lag: the first tick shows the action
  AdaptiveSmc hi(p), lo(p);
  const WheelCommand a = hi.update({0.0, 20.0, 10.0, 2500.0, 0.0}, 0.001);  // slip 0.5
  const WheelCommand b = lo.update({0.0, 20.0, 19.8, 2500.0, 0.0}, 0.001);  // slip 0.01
  EXPECT_EQ(a.phase, Phase::Braking);
  EXPECT_LT(a.brake_torque, 2500.0);
  EXPECT_GT(b.brake_torque, a.brake_torque);
  EXPECT_DOUBLE_EQ(a.slip_ref, 0.15);
}

TEST(AdaptiveSmc, AdaptationLowersMuHatWhenSlipRunsAway) {
  AdaptiveSmc c(params());
  const double mu0 = c.state().mu_hat;
  c.update({0.0, 20.0, 10.0, 2500.0, 0.0}, 0.001);  // x > 0, phi_hat < 0
  EXPECT_LT(c.state().mu_hat, mu0);
  AdaptiveSmc d(params());
  d.update({0.0, 20.0, 19.8, 2500.0, 0.0}, 0.001);  // x < 0
  EXPECT_GT(d.state().mu_hat, mu0);
}

TEST(AdaptiveSmc, ProjectionKeepsMuHatInBounds) {
  auto p = params();
  p.lambda = 1e-3;  // violent adaptation
  AdaptiveSmc c(p);
  for (int i = 0; i < 1000; ++i) c.update({i * 0.001, 20.0, 5.0, 2500.0, 0.0}, 0.001);
  EXPECT_DOUBLE_EQ(c.state().mu_hat, p.mu_min);
  AdaptiveSmc d(p);
  for (int i = 0; i < 1000; ++i) d.update({i * 0.001, 20.0, 19.5, 2500.0, 0.0}, 0.001);  // slip below s_d
  EXPECT_DOUBLE_EQ(d.state().mu_hat, p.mu_max);
}

TEST(AdaptiveSmc, BrakeTorqueStaysWithinZeroAndTmax) {
  auto p = params();
  p.max_brake_torque = 3000.0;
  p.K = 5000.0;  // a large switching term pushes u far both ways
  p.smoothing = Smoothing::BoundaryLayer;
  AdaptiveSmc c(p);
  for (int i = 0; i < 2000; ++i) {
    const double vw = 20.0 * (0.5 + 0.5 * std::sin(i * 0.05));
    const WheelCommand cmd = c.update({i * 0.001, 20.0, vw, 2500.0, 0.0}, 0.001);
    ASSERT_GE(cmd.brake_torque, 0.0);
    ASSERT_LE(cmd.brake_torque, 3000.0);
  }
}

TEST(AdaptiveSmc, TractionLawCutsTheEngineTorqueOfASpinningWheel) {
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;
  AdaptiveSmc c(p);
  const WheelCommand cmd = c.update({0.0, 5.0, 8.0, 0.0, 1500.0}, 0.001);  // slip -0.375
  EXPECT_EQ(cmd.phase, Phase::Traction);
  EXPECT_LT(cmd.drive_torque, 1500.0);
  EXPECT_GE(cmd.drive_torque, 0.0);
  EXPECT_DOUBLE_EQ(cmd.slip_ref, -0.1);
}

TEST(AdaptiveSmc, ActivationWindowSpeedAndDemand) {
  auto p = params();
  p.active_from = 1.1;
  p.active_until = 3.6;
  AdaptiveSmc c(p);
  EXPECT_EQ(c.update({1.0, 20.0, 10.0, 2500.0, 0.0}, 0.001).phase, Phase::Inactive);
  EXPECT_DOUBLE_EQ(c.update({1.0, 20.0, 10.0, 2500.0, 0.0}, 0.001).brake_torque, 2500.0);  // driver passes through
  EXPECT_EQ(c.update({1.2, 20.0, 10.0, 2500.0, 0.0}, 0.001).phase, Phase::Braking);
  EXPECT_EQ(c.update({3.6, 20.0, 10.0, 2500.0, 0.0}, 0.001).phase, Phase::Inactive);
  EXPECT_EQ(c.update({2.0, 0.5, 0.4, 2500.0, 0.0}, 0.001).phase, Phase::Inactive);  // below min_speed
  EXPECT_EQ(c.update({2.0, 20.0, 20.0, 5.0, 0.0}, 0.001).phase, Phase::Inactive);   // demand under the threshold
}

TEST(AdaptiveSmc, BoundaryLayerWidensWithTheSensorEdgePeriod) {
  // width = boundary_layer + (2 K / pi) travel / v*: the switching term K sat(x / width) / b_hat.
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;
  p.boundary_layer = 0.5;
  for (double v : {25.0, 5.0}) {
    AdaptiveSmc fixed(p);
    auto q = p;
    q.boundary_layer_travel = 0.04;
    AdaptiveSmc wide(q);
    const WheelMeasurement m{0.0, v, v * (1.0 - 0.15) + 0.1, 2500.0, 0.0};  // x = -0.1 m/s, inside both
    const SmcTerms t = fixed.terms(m, Phase::Braking, 0.15);
    ASSERT_NEAR(t.x, -0.1, 1e-12);
    const double w = 0.5 + 2.0 * 200.0 / std::acos(-1.0) * 0.04 / v;
    const double du = fixed.update(m, 0.001).control - wide.update(m, 0.001).control;
    EXPECT_NEAR(du * t.b_hat, 200.0 * t.x / 0.5 - 200.0 * t.x / w, 1e-9) << v;
  }
}

TEST(AdaptiveSmc, RegressorSlipMinReadsTheTireAtTheFloorWhileBraking) {
  auto p = params();
  p.regressor_slip_min = 0.0;
  AdaptiveSmc floor(p), paper(params());
  // A sensed slip of -0.02 while braking: the paper's regressor is a driving force (phi_hat > 0),
  // the floored one the tire at slip 0 (no force, phi_hat = 0).
  const WheelMeasurement m{0.0, 20.0, 20.4, 2500.0, 0.0};
  EXPECT_GT(paper.terms(m, Phase::Braking, 0.15).phi_hat, 0.0);
  EXPECT_DOUBLE_EQ(floor.terms(m, Phase::Braking, 0.15).phi_hat, 0.0);
  // Above the floor, and in traction, nothing changes.
  const WheelMeasurement b{0.0, 20.0, 17.0, 2500.0, 0.0};
  EXPECT_DOUBLE_EQ(floor.terms(b, Phase::Braking, 0.15).phi_hat, paper.terms(b, Phase::Braking, 0.15).phi_hat);
  const WheelMeasurement d{0.0, 5.0, 8.0, 0.0, 1500.0};
  EXPECT_DOUBLE_EQ(floor.terms(d, Phase::Traction, -0.1).phi_hat, paper.terms(d, Phase::Traction, -0.1).phi_hat);
  // mu_hat does not move at a sensed slip below the floor (phi_hat = 0).
  const double mu0 = floor.state().mu_hat;
  floor.update(m, 0.001);
  EXPECT_DOUBLE_EQ(floor.state().mu_hat, mu0);
}

TEST(AdaptiveSmc, RegressorFloorAtReferenceReadsTheTireAtTheReferenceBelowIt) {
  auto p = params();
  p.regressor_floor_at_reference = true;
  AdaptiveSmc floor(p), paper(params());
  // Braking, sensed slip 0.05 < s_d = 0.15: phi_hat is the paper's at a wheel with slip s_d exactly.
  const WheelMeasurement m{0.0, 20.0, 19.0, 2500.0, 0.0};
  const WheelMeasurement at_ref{0.0, 20.0, 20.0 * (1.0 - 0.15), 2500.0, 0.0};
  EXPECT_DOUBLE_EQ(floor.terms(m, Phase::Braking, 0.15).phi_hat, paper.terms(at_ref, Phase::Braking, 0.15).phi_hat);
  EXPECT_NE(floor.terms(m, Phase::Braking, 0.15).phi_hat, paper.terms(m, Phase::Braking, 0.15).phi_hat);
  // A negative sensed slip no longer reads as a driving force.
  const WheelMeasurement neg{0.0, 20.0, 20.4, 2500.0, 0.0};
  EXPECT_LT(floor.terms(neg, Phase::Braking, 0.15).phi_hat, 0.0);
  // Above the reference (past it, toward the peak and beyond) the sensed slip is used.
  const WheelMeasurement b{0.0, 20.0, 14.0, 2500.0, 0.0};
  EXPECT_DOUBLE_EQ(floor.terms(b, Phase::Braking, 0.15).phi_hat, paper.terms(b, Phase::Braking, 0.15).phi_hat);
  // Traction: min(s, s_d); a wheel spinning less than asked (s = -0.02 > -0.1) is read at s_d.
  const WheelMeasurement d{0.0, 5.0, 5.0 / 0.98, 0.0, 1500.0};
  const WheelMeasurement d_ref{0.0, 5.0, 5.0 / 0.9, 0.0, 1500.0};
  EXPECT_NEAR(floor.terms(d, Phase::Traction, -0.1).phi_hat, paper.terms(d_ref, Phase::Traction, -0.1).phi_hat, 1e-9);
}

TEST(AdaptiveSmc, SlipRefSpeedLowersTheReferenceAsVStarSquared) {
  // s_d(v*) = s_d v*^2 / (v*^2 + v_c^2): at v* = v_c it is s_d / 2; at 10 v_c, s_d 100 / 101.
  auto p = params();
  p.slip_ref_speed = 3.0;
  for (double v : {3.0, 30.0}) {
    AdaptiveSmc c(p);
    const WheelMeasurement m{0.0, v, 0.9 * v, 2500.0, 0.0};
    EXPECT_DOUBLE_EQ(c.update(m, 0.001).slip_ref, 0.15 * v * v / (v * v + 9.0)) << v;
  }
  AdaptiveSmc paper(params());
  EXPECT_DOUBLE_EQ(paper.update(WheelMeasurement{0.0, 3.0, 2.7, 2500.0, 0.0}, 0.001).slip_ref, 0.15);
}

TEST(AdaptiveSmc, AdaptationSpeedFadesTheRatesAsVStarSquared) {
  // One tick from the same state: the change of mu_hat is the paper's times v*^2 / (v*^2 + v_a^2).
  auto p = params();
  p.lambda_d = 3e-3;
  auto q = p;
  q.adaptation_speed = 4.0;
  const double v = 4.0;  // v* = v_a: exactly half
  AdaptiveSmc full(p), faded(q);
  const WheelMeasurement m{0.0, v, 0.95 * v, 2500.0, 0.0};  // slip 0.05 < s_d: x < 0, both move
  const double mu0 = full.state().mu_hat;
  full.update(m, 0.001);
  faded.update(m, 0.001);
  ASSERT_NE(full.state().mu_hat, mu0);
  EXPECT_NEAR(faded.state().mu_hat - mu0, 0.5 * (full.state().mu_hat - mu0), 1e-12);
  ASSERT_NE(full.state().d_hat, 0.0);
  EXPECT_NEAR(faded.state().d_hat, 0.5 * full.state().d_hat, 1e-12);
}

// lambda_d: the lumped-disturbance adaptation (docs/controller.md, "Through a real signal chain").

TEST(AdaptiveSmc, WithoutLambdaDThereIsNoDisturbanceEstimate) {
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;
  AdaptiveSmc a(p);
  p.lambda_d = 1e-3;
  AdaptiveSmc b(p);
  // The first tick: d_hat starts at 0, so both give the paper's command.
  const WheelCommand ca = a.update({0.0, 20.0, 19.0, 2500.0, 0.0}, 0.001);
  const WheelCommand cb = b.update({0.0, 20.0, 19.0, 2500.0, 0.0}, 0.001);
  EXPECT_DOUBLE_EQ(ca.brake_torque, cb.brake_torque);
  EXPECT_DOUBLE_EQ(a.state().d_hat, 0.0);
  // d d_hat/dt = x / lambda_d, one Euler step: x = (20 - 19) - 0.15 x 20 = -2 m/s.
  EXPECT_NEAR(b.state().d_hat, 0.001 * -2.0 / 1e-3, 1e-12);
}

TEST(AdaptiveSmc, DisturbanceAdaptationLeavesTheFreeRollingTrap) {
  // A free-rolling wheel (r w = v, slip 0: phi_hat = 0, so mu_hat cannot move) under full
  // demand: the paper's law with K = 200 and T_b over-estimated by 25 % asks for a constant
  // small torque for ever; with d_hat the request grows until it reaches the driver's demand,
  // where the conditional integration stops d_hat.
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;
  AdaptiveSmc a(p);
  p.lambda_d = 1e-3;
  AdaptiveSmc b(p);
  const WheelMeasurement m{0.0, 20.0, 20.0, 2500.0, 0.0};
  const double first = a.update(m, 0.001).brake_torque;
  double last_a = first, last_b = 0.0, d_at_limit = 0.0;
  for (int i = 0; i < 400; ++i) {
    last_a = a.update(m, 0.001).brake_torque;
    const double prev_b = last_b;
    last_b = b.update(m, 0.001).brake_torque;
    if (last_b < 2500.0) {
      ASSERT_GE(last_b, prev_b);  // d_hat only ever adds brake here
    } else if (d_at_limit == 0.0) {
      d_at_limit = b.state().d_hat;
    }
  }
  EXPECT_DOUBLE_EQ(last_a, first);
  EXPECT_LT(first, 1000.0);
  // Frozen on the tick it reaches the demand (the modulator's source): at most one tick's
  // step (dt x / lambda_d) / b_hat = 0.001 x 3 / 1e-3 / (0.375 / 1.625) = 13 N m above it.
  EXPECT_GE(last_b, 2500.0);
  EXPECT_LT(last_b, 2500.0 + 14.0);
  EXPECT_LT(d_at_limit, 0.0);
  // Frozen once the request is at the demand: one more tick of the held request does not wind up.
  const double d_held = b.state().d_hat;
  b.update(m, 0.001);
  EXPECT_DOUBLE_EQ(b.state().d_hat, d_held);
}

TEST(AdaptiveSmc, DisturbanceEstimateIsFrozenAtZeroBrakeAndProjected) {
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;
  p.lambda_d = 1e-6;  // violent
  AdaptiveSmc c(p);
  // slip 0.5: x > 0, the law asks for no brake at all: d_hat must not grow.
  for (int i = 0; i < 100; ++i) {
    const WheelCommand cmd = c.update({i * 0.001, 20.0, 10.0, 2500.0, 0.0}, 0.001);
    ASSERT_DOUBLE_EQ(cmd.brake_torque, 0.0);
  }
  EXPECT_DOUBLE_EQ(c.state().d_hat, 0.0);
  // Far below the reference the estimate runs to the model's bound -Pi and stays there.
  AdaptiveSmc d(p);
  const WheelMeasurement m{0.0, 20.0, 19.9, 1.0e6, 0.0};  // a demand the request never reaches
  d.update(m, 0.001);
  const double Pi = d.terms(m, Phase::Braking, 0.15).Pi;
  for (int i = 0; i < 2000; ++i) d.update(m, 0.001);  // 2.9 m/s / 1e-6 s^2: Pi is reached in ~100 ticks
  EXPECT_DOUBLE_EQ(d.state().d_hat, -Pi);
}

// The paper's plant, eqs. (1)-(2), with the controller's own (25 % off) parameters, so that
// the one error left is the paper's on the driver's torque: the law takes T_b_hat = 1.25 T_b,
// a constant b 0.25 T_b too much in its dx/dt, so the wheel is under-braked. With the boundary
// layer the paper's law settles off the surface, at x = -phi b 0.25 T_b / K; d_hat removes it.
double settled_x(std::optional<double> lambda_d) {
  auto p = params(0.25);
  p.smoothing = Smoothing::BoundaryLayer;
  p.boundary_layer = 0.5;
  p.mu_init = 0.7;  // the true mu: only the torque error is unknown
  p.lambda = 1e12;  // and mu_hat held there
  p.lambda_d = lambda_d;
  AdaptiveSmc c(p);
  const WheelModel& m = c.estimated_model();  // the plant: the law's own parameters
  const double mu = 0.7, s_d = 0.15, dt = 1e-4;
  const double r = m.wheel_radius, I = m.wheel_inertia, M = m.mass, fz = M * m.gravity;
  double v = 20.0, vw = v * (1.0 - s_d);
  for (int i = 0; i < 5000; ++i) {  // 0.5 s
    const WheelCommand cmd = c.update({i * dt, v, vw, 2500.0, 0.0}, dt);
    const double T = -cmd.brake_torque;
    const double s = (v - vw) / std::max(v, vw);
    const double fx = -mu / m.tire.mu0 * tire::nominal_force(m.tire, s, fz);
    const double frr = (m.c1 + m.c2 * v * v) * fz;
    const double vdot = (fx - frr - m.air_drag * v * v) / M;
    const double rwdot = r * (T - m.viscous_friction * vw / r - r * frr - r * fx) / I;
    v += dt * vdot;
    vw += dt * rwdot;
  }
  return (v - vw) - s_d * v;
}

TEST(AdaptiveSmc, DisturbanceAdaptationRemovesTheBoundaryLayerOffset) {
  const double x_paper = settled_x(std::nullopt);
  const double x_d = settled_x(1e-4);  // PI loop s^2 + (K / phi) s + 1 / lambda_d: slow root 26 1/s
  // The layer's proportional law: K x / phi balances -b 0.25 T_b, b = r_hat / I_hat.
  const double b = 0.375 / 1.625;
  EXPECT_NEAR(x_paper, -0.5 * b * 0.25 * 2500.0 / 200.0, 0.01);
  EXPECT_LT(std::abs(x_d), 1e-3);
}

TEST(Passthrough, DriverTorquesPassClipped) {
  Passthrough p(2000.0);
  const WheelCommand c = p.update({0.0, 20.0, 0.0, 2500.0, 10.0}, 0.001);
  EXPECT_DOUBLE_EQ(c.brake_torque, 2000.0);
  EXPECT_DOUBLE_EQ(c.drive_torque, 10.0);
  EXPECT_EQ(c.phase, Phase::Inactive);
}

// hold_speed: the low-speed hold (docs/controller.md, "Low-speed hold").

TEST(AdaptiveSmc, HoldSpeedUnsetChangesNothingAboveAndBelowIt) {
  // hold_fraction and hold_window alone (hold_speed unset) leave every command as before.
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;
  auto q = p;
  q.hold_fraction = 0.5;
  q.hold_window = 0.01;
  AdaptiveSmc a(p), b(q);
  for (int i = 0; i < 400; ++i) {
    const double v = 10.0 - 0.02 * i;  // 10 m/s down to 2 m/s
    const WheelMeasurement m{0.001 * i, v, (0.9 + 0.05 * std::sin(0.3 * i)) * v, 2500.0, 0.0};
    const WheelCommand ca = a.update(m, 0.001), cb = b.update(m, 0.001);
    ASSERT_EQ(ca.brake_torque, cb.brake_torque) << i;
    ASSERT_EQ(ca.phase, cb.phase) << i;
  }
}

TEST(AdaptiveSmc, HoldSpeedHoldsAFractionOfTheLearnedMeanBrakeAndStaysActive) {
  auto p = params();
  p.smoothing = Smoothing::BoundaryLayer;
  p.hold_speed = 5.0;
  p.hold_fraction = 0.8;
  p.hold_window = 0.05;
  p.mu_max = 1.2;
  AdaptiveSmc c(p);
  // Above v_hold the law modulates; the mean it learns is an exponential mean of its brake.
  double mean = 0.0;
  const double a = 0.001 / 0.05;
  int i = 0;
  for (; i < 300; ++i) {
    const double v = 8.0 - 0.01 * i;  // 8 m/s down to 5.01 m/s
    const WheelMeasurement m{0.001 * i, v, (0.88 + 0.04 * std::sin(0.2 * i)) * v, 2500.0, 0.0};
    const WheelCommand cmd = c.update(m, 0.001);
    ASSERT_EQ(cmd.phase, Phase::Braking);
    mean = mean > 0.0 ? mean + a * (cmd.brake_torque - mean) : cmd.brake_torque;
  }
  ASSERT_GT(mean, 100.0);
  const double mu_hat = c.state().mu_hat;
  const WheelModel& h = c.estimated_model();
  const double expected = std::min({0.8 * mean, mu_hat * h.mass * h.gravity * h.wheel_radius, 2500.0});
  // Below it: a constant brake, whatever the (aliased) sensed wheel speed does, even when the
  // sensed v* swings back above v_hold (latched); mu_hat frozen; the law still active.
  for (int k = 0; k < 200; ++k, ++i) {
    const double v = 4.9 - 0.01 * k;
    const double vw = (k > 0 && k % 7 == 0) ? 1.3 * v + 1.0 : (k % 3 == 0 ? 0.2 * v : 1.05 * v);
    const WheelCommand cmd = c.update(WheelMeasurement{0.001 * i, v, vw, 2500.0, 0.0}, 0.001);
    ASSERT_EQ(cmd.phase, Phase::Braking) << k;
    ASSERT_NEAR(cmd.brake_torque, expected, 1e-9 * expected) << k;
    ASSERT_EQ(c.state().mu_hat, mu_hat) << k;
  }
  // Never above the driver's demand.
  EXPECT_DOUBLE_EQ(c.update(WheelMeasurement{0.001 * i, 3.0, 3.0, 0.5 * expected, 0.0}, 0.001).brake_torque,
                   0.5 * expected);
  // Releasing the pedal ends the phase: the next stop learns afresh (no hold at its start).
  EXPECT_EQ(c.update(WheelMeasurement{0.001 * i, 3.0, 3.0, 0.0, 0.0}, 0.001).phase, Phase::Inactive);
  EXPECT_FALSE(c.state().holding);
}

}  // namespace
}  // namespace tl::ctrl
