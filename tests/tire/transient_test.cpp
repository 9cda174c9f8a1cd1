// The low-speed treatment: transient slip, adhesion limit, low-speed damping.
#include "tractionlab/tire/transient.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace tl::tire {
namespace {

LongitudinalParams paper() {
  LongitudinalParams p;
  p.direct = {10.0, 1.9, 1.0, 0.97, 0.0, 0.0};
  return p;
}

TEST(TransientSlip, RelaxesToTheKinematicSlipWithTimeConstantSigmaOverV) {
  TransientParams p;
  p.relaxation_length = 0.2;
  TransientState st;
  const double v = 20.0, v_s = 2.0;  // kinematic slip 0.1
  const double tau = p.relaxation_length / v;
  advance(st, p, v_s, v, tau, 1.0);
  EXPECT_NEAR(st.slip, 0.1 * (1.0 - std::exp(-1.0)), 1e-12);
  for (int i = 0; i < 300; ++i) advance(st, p, v_s, v, 0.001, 1.0);  // 30 tau
  EXPECT_NEAR(st.slip, 0.1, 1e-9);
}

TEST(TransientSlip, StepIsExactWhateverTheStep) {
  TransientParams p;
  TransientState a, b;
  advance(a, p, 1.0, 10.0, 0.01, 1.0);
  for (int i = 0; i < 10; ++i) advance(b, p, 1.0, 10.0, 0.001, 1.0);
  EXPECT_NEAR(a.slip, b.slip, 1e-14);
  TransientState c;  // a huge step lands on the steady state, never beyond it
  advance(c, p, 1.0, 10.0, 100.0, 1.0);
  EXPECT_NEAR(c.slip, 0.1, 1e-15);
}

TEST(TransientSlip, AtStandstillTheDeflectionIntegratesTheSlipVelocity) {
  TransientParams p;
  p.relaxation_length = 0.1;
  TransientState st;
  advance(st, p, 0.001, 0.0, 0.002, 1.0);  // 2 um of deflection
  EXPECT_NEAR(st.slip * p.relaxation_length, 2e-6, 1e-18);
}

TEST(TransientSlip, AdhesionLimitBindsOnlyAtLowSpeed) {
  TransientParams p;
  p.v_low = 2.0;
  const double s_adh = adhesion_slip(paper(), 4000.0, 0.8);
  EXPECT_NEAR(s_adh, 1.0 / (10.0 * 1.9), 1e-6);  // F_peak / C_kappa = D / (B C D)
  TransientState st{1.0};                        // a wheel that slid to a stop
  advance(st, p, 0.0, 0.0, 0.001, s_adh);
  EXPECT_NEAR(st.slip, s_adh, 1e-15);
  TransientState mid{1.0};
  advance(mid, p, 1.0, 1.0, 1e-9, s_adh);  // at v_low / 2 the bound is halfway to 1
  EXPECT_NEAR(mid.slip, s_adh + 0.5 * (1.0 - s_adh), 1e-6);
  TransientState fast{1.0};
  advance(fast, p, 10.0, 10.0, 0.001, s_adh);  // a locked wheel at speed keeps s_t = 1
  EXPECT_NEAR(fast.slip, 1.0, 1e-15);
}

// Below v_low a locked wheel still slides: the bound holds the deflection, but the
// force is the sliding friction F(1) = 0.9145 mu F_z of the curve, not the force at
// the bound, which for this tire is 0.92-1.00 mu F_z from 1.9 m/s down to 0.1 m/s (the
// bound passes the peak slip 0.18 near 0.3 m/s) and 0.76 mu F_z at rest.
TEST(TransientSlip, ALockedWheelBelowVLowSlidesAtTheLockedWheelForce) {
  TransientParams p;
  p.v_low = 2.0;
  const auto tire = paper();
  const double fz = 4000.0, mu = 0.8;
  const double s_adh = adhesion_slip(tire, fz, mu);
  // With and without the low-speed damping (34.5 kN s/m: the paper's auto value): a
  // sliding patch has no damping, which would add c v_s up to the peak mu F_z.
  for (double c0 : {0.0, 34500.0})
  for (double v : {1.9, 1.0, 0.3, 0.01, 1e-5}) {
    p.damping = c0;
    TransientState st{1.0};
    advance(st, p, v, v, 0.001, s_adh);  // w = 0: v_s = V* = v
    const double lim = s_adh + (1.0 - s_adh) * v / p.v_low;
    EXPECT_NEAR(st.slip, lim, 1e-15) << v;  // the deflection is bounded
    EXPECT_DOUBLE_EQ(st.force_slip, 1.0) << v;  // the force reads the sliding slip
    EXPECT_TRUE(st.sliding) << v;
    const double f = transient_fx(tire, p, st, v, v, fz, mu, 0.001, 400.0);
    const double closed = -mu * fz * std::sin(1.9 * std::atan(10.0 - 0.97 * (10.0 - std::atan(10.0))));  // eq. (9) at s = 1
    EXPECT_NEAR(f, closed, 1e-9 * fz) << v << " c0 " << c0;
    EXPECT_NEAR(f / (mu * fz), -0.9145, 1e-4);
  }
  // At rest (v_s = 0) nothing slides: the force is the spring's at the bound.
  TransientState rest{1.0};
  advance(rest, p, 0.0, 0.0, 0.001, s_adh);
  EXPECT_DOUBLE_EQ(rest.force_slip, rest.slip);
  EXPECT_FALSE(rest.sliding);
  // The wheel pushed the other way while deflected forward: the state leaves the bound, no sliding.
  TransientState back{s_adh};
  advance(back, p, -0.01, 0.01, 0.001, s_adh);
  EXPECT_DOUBLE_EQ(back.force_slip, back.slip);
  EXPECT_LT(back.slip, s_adh);
}

TEST(LowSpeedDamping, FadesOutSmoothlyByVLow) {
  TransientParams p;
  p.damping = 1000.0;
  p.v_low = 2.0;
  EXPECT_DOUBLE_EQ(low_speed_damping(p, 0.0), 1000.0);
  EXPECT_NEAR(low_speed_damping(p, 1.0), 500.0, 1e-9);
  EXPECT_DOUBLE_EQ(low_speed_damping(p, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(low_speed_damping(p, 30.0), 0.0);
  EXPECT_NEAR(low_speed_damping(p, 1.999), 0.0, 1e-3);  // continuous at v_low
}

TEST(LowSpeedDamping, ImplicitAndCappedByFriction) {
  TransientParams p;
  p.damping = 1e6;
  const auto tire = paper();
  TransientState st;
  const double f = transient_fx(tire, p, st, 1.0, 0.0, 4000.0, 0.5, 0.001, 400.0);
  EXPECT_NEAR(f, -0.5 * 4000.0, 1e-9);  // capped at the friction peak mu D F_z
  const double g = transient_fx(tire, p, st, 1e-4, 0.0, 4000.0, 0.5, 0.001, 400.0);
  // c / (1 + c dt / m) -> m / dt: the damping can at most stop the slip velocity in one step.
  EXPECT_NEAR(g, -1e-4 * 1e6 / (1.0 + 1e6 * 0.001 / 400.0), 1e-9);
  EXPECT_LT(std::abs(g), 400.0 * 1e-4 / 0.001 + 1e-9);
}

TEST(LowSpeedDamping, CriticalDampingFormula) {
  EXPECT_NEAR(critical_damping(76000.0, 0.1, 400.0), 2.0 * std::sqrt(760000.0 * 400.0), 1e-9);
}

}  // namespace
}  // namespace tl::tire
