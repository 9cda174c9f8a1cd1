// The baseline ABS controllers: bang-bang on slip with a hydraulic lag, and the
// rule-based wheel-acceleration cycle. Synthetic measurement sequences for the
// documented phases and rates, limits, activation and reset; then both against
// a one-wheel model written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "tractionlab/controllers/bang_bang.hpp"
#include "tractionlab/controllers/rule_based.hpp"
#include "tractionlab/tire/magic_formula.hpp"

namespace tl::ctrl {
namespace {

constexpr double kDt = 1e-3;  // control tick, s

// A measurement at vehicle speed v with circumferential wheel speed giving slip s (braking).
WheelMeasurement at_slip(double v, double s, double demand, double t = 0.0) {
  return WheelMeasurement{t, v, v * (1.0 - s), demand, 0.0};
}

// A tiny deterministic generator for the randomised limit tests.
struct Lcg {
  std::uint64_t x = 12345;
  double next() {  // uniform in [0, 1)
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
  }
};

// ---------------------------------------------------------------- bang-bang

TEST(BangBang, TorqueRampIsDelayedByTheHydraulicLag) {
  // Slip below the reference from the first braking tick: the valve command is +1,
  // the lag gives c = 1 - exp(-t/tau), and T = R (t - tau (1 - exp(-t/tau))):
  // after a few tau the ramp R t is delayed by exactly tau.
  BangBangParams p;
  p.max_brake_torque = 1e6;
  BangBang c(p);
  const double R = p.torque_rate, tau = p.hydraulic_lag;
  for (int k = 1; k <= 100; ++k) {
    const WheelCommand out = c.update(at_slip(20.0, 0.05, 1e6), kDt);
    const double t = k * kDt;
    EXPECT_NEAR(c.state().valve, 1.0 - std::exp(-t / tau), 1e-12) << t;
    EXPECT_NEAR(out.brake_torque, R * (t - tau * (1.0 - std::exp(-t / tau))), 1e-6 * R * t) << t;
    if (k == 10) {
      EXPECT_NEAR(c.state().valve, 1.0 - std::exp(-1.0), 1e-12);  // 63 % after one tau
    }
  }
  EXPECT_NEAR(c.state().torque, R * (0.1 - tau), R * tau * std::exp(-10.0) + 1e-6);  // 10 tau
}

TEST(BangBang, ReleasesAboveTheReferenceAfterTheLag) {
  BangBangParams p;
  p.max_brake_torque = 1e6;
  BangBang c(p);
  for (int k = 0; k < 100; ++k) c.update(at_slip(20.0, 0.1, 1e6), kDt);  // building, c ~ 1
  EXPECT_GT(c.state().valve, 0.9999);
  // Slip above the reference: the command reverses; through the lag the torque keeps
  // rising until c crosses 0, at tau ln 2, then falls at up to R.
  double prev = c.state().torque, peak_t = -1.0;
  for (int k = 1; k <= 100; ++k) {
    const WheelCommand out = c.update(at_slip(20.0, 0.3, 1e6), kDt);
    if (peak_t < 0.0 && out.brake_torque < prev) peak_t = (k - 1) * kDt;
    prev = out.brake_torque;
  }
  EXPECT_NEAR(peak_t, p.hydraulic_lag * std::log(2.0), kDt);
  EXPECT_LT(c.state().valve, -0.9999);
  // Exactly at the reference the relay commands 0: the valve relaxes to hold.
  for (int k = 0; k < 200; ++k) c.update(at_slip(20.0, 0.2, 1e6), kDt);
  EXPECT_NEAR(c.state().valve, 0.0, 1e-6);
}

TEST(BangBang, TorqueStaysWithinZeroAndTheDriversDemandCappedByTmax) {
  BangBangParams p;
  p.max_brake_torque = 2000.0;
  BangBang c(p);
  Lcg rng;
  for (int k = 0; k < 20000; ++k) {
    const double demand = 3000.0 * rng.next();
    const double s = rng.next() < 0.5 ? 0.1 * rng.next() : 0.3 + 0.7 * rng.next();
    const WheelCommand out = c.update(at_slip(10.0 + 10.0 * rng.next(), s, demand), kDt);
    EXPECT_GE(out.brake_torque, 0.0);
    EXPECT_LE(out.brake_torque, std::min(demand, p.max_brake_torque));
    EXPECT_NEAR(out.control, std::min(demand, p.max_brake_torque) - out.brake_torque, 1e-9);
  }
  // A long build saturates at the cap (the master cylinder), not beyond it.
  for (int k = 0; k < 2000; ++k) c.update(at_slip(20.0, 0.0, 1500.0), kDt);
  EXPECT_DOUBLE_EQ(c.state().torque, 1500.0);
  // A long release saturates at 0.
  for (int k = 0; k < 2000; ++k) c.update(at_slip(20.0, 0.9, 1500.0), kDt);
  EXPECT_DOUBLE_EQ(c.state().torque, 0.0);
}

TEST(BangBang, InactiveWithoutBrakeDemandOrBelowMinSpeed) {
  BangBangParams p;
  p.max_brake_torque = 2000.0;
  BangBang c(p);
  WheelMeasurement m = at_slip(20.0, 0.5, 0.0);
  m.drive_demand = 300.0;
  WheelCommand out = c.update(m, kDt);
  EXPECT_EQ(out.phase, Phase::Inactive);
  EXPECT_EQ(out.brake_torque, 0.0);
  EXPECT_EQ(out.slip_ref, 0.0);
  EXPECT_EQ(out.drive_torque, 300.0);
  // Below the minimum speed the driver's torque passes through (capped by T_max).
  out = c.update(WheelMeasurement{0.0, 0.5, 0.1, 2500.0, 0.0}, kDt);
  EXPECT_EQ(out.phase, Phase::Inactive);
  EXPECT_EQ(out.brake_torque, 2000.0);
  // Regulating: phase Braking, the reference it uses, no friction estimate.
  out = c.update(at_slip(20.0, 0.05, 1000.0), kDt);
  EXPECT_EQ(out.phase, Phase::Braking);
  EXPECT_EQ(out.slip_ref, p.slip_ref);
  EXPECT_EQ(out.mu_est, 0.0);
}

TEST(BangBang, ResetRestoresTheInitialState) {
  BangBang c(BangBangParams{});
  BangBang fresh(BangBangParams{});
  for (int k = 0; k < 300; ++k) c.update(at_slip(20.0, k < 150 ? 0.05 : 0.5, 2000.0), kDt);
  EXPECT_NE(c.state().torque, 0.0);
  c.reset();
  EXPECT_EQ(c.state().torque, 0.0);
  EXPECT_EQ(c.state().valve, 0.0);
  EXPECT_FALSE(c.state().active);
  for (int k = 0; k < 50; ++k) {
    const auto m = at_slip(20.0, 0.1, 2000.0);
    EXPECT_EQ(c.update(m, kDt).brake_torque, fresh.update(m, kDt).brake_torque);
  }
}

// --------------------------------------------------------------- rule-based

// Feeds a RuleBasedAbs wheel speeds that realise a chosen circumferential wheel
// acceleration (m/s^2) and slip each tick (the vehicle speed is chosen to match).
struct Rig {
  RuleBasedAbs abs;
  double rw = 20.0;  // m/s
  double t = 0.0;
  double demand = 3000.0;
  WheelCommand last{};
  explicit Rig(const RuleBasedAbsParams& p) : abs(p) { tick(0.0, 0.0); }  // first sample: a_w = 0
  AbsCyclePhase tick(double aw, double slip) {
    rw += aw * kDt;
    t += kDt;
    last = abs.update(WheelMeasurement{t, rw / (1.0 - slip), rw, demand, 0.0}, kDt);
    return abs.state().phase;
  }
};

RuleBasedAbsParams rule_params() {
  RuleBasedAbsParams p;
  p.max_brake_torque = 5000.0;
  return p;
}

TEST(RuleBasedAbs, WheelAccelerationComesFromSuccessiveSamples) {
  RuleBasedAbs c(rule_params());
  c.update(WheelMeasurement{0.0, 20.0, 20.0, 1000.0, 0.0}, kDt);
  EXPECT_EQ(c.state().wheel_accel, 0.0);  // no previous sample
  c.update(WheelMeasurement{kDt, 20.0, 19.99, 1000.0, 0.0}, kDt);
  EXPECT_NEAR(c.state().wheel_accel, -10.0, 1e-9);
  // With a filter the same step is seen through a first-order lag.
  auto p = rule_params();
  p.accel_filter_time = 0.01;
  RuleBasedAbs f(p);
  f.update(WheelMeasurement{0.0, 20.0, 20.0, 1000.0, 0.0}, kDt);
  f.update(WheelMeasurement{kDt, 20.0, 19.99, 1000.0, 0.0}, kDt);
  EXPECT_NEAR(f.state().wheel_accel, -10.0 * (1.0 - std::exp(-0.1)), 1e-9);
}

TEST(RuleBasedAbs, TheFullCycleFollowsTheDocumentedPhasesAndRates) {
  const auto p = rule_params();
  Rig rig(p);
  using P = AbsCyclePhase;
  const double a = p.decel_threshold, pa = p.accel_threshold, pA = p.accel_threshold_high;
  const double lam = p.slip_threshold;

  // 1 Build: a stable wheel, torque rising at the build rate.
  double T0 = rig.last.brake_torque;
  for (int k = 0; k < 20; ++k) EXPECT_EQ(rig.tick(-8.0, 0.05), P::Build);
  EXPECT_NEAR(rig.last.brake_torque - T0, 20 * kDt * p.build_rate, 1e-6);
  EXPECT_EQ(rig.last.phase, Phase::Braking);
  EXPECT_EQ(rig.last.slip_ref, lam);
  EXPECT_EQ(rig.last.mu_est, 0.0);

  // The wheel decelerates past -a below the slip threshold: 2 HoldDecel, torque held.
  EXPECT_EQ(rig.tick(-(a + 5.0), 0.08), P::HoldDecel);
  T0 = rig.last.brake_torque;
  for (int k = 0; k < 5; ++k) EXPECT_EQ(rig.tick(-(a + 5.0), 0.10), P::HoldDecel);
  EXPECT_EQ(rig.last.brake_torque, T0);

  // Slip past lambda: 3 Release at the release rate, kept while the deceleration lasts.
  EXPECT_EQ(rig.tick(-(a + 5.0), lam + 0.02), P::Release);
  EXPECT_NEAR(T0 - rig.last.brake_torque, kDt * p.release_rate, 1e-6);
  EXPECT_EQ(rig.abs.state().cycles, 1);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(rig.tick(-(a + 1.0), lam + 0.05), P::Release);
  EXPECT_NEAR(T0 - rig.last.brake_torque, 10 * kDt * p.release_rate, 1e-6);

  // The deceleration is gone: 4 HoldLow.
  EXPECT_EQ(rig.tick(-2.0, lam + 0.05), P::HoldLow);
  T0 = rig.last.brake_torque;
  // The wheel spins up past +a: 6 HoldHigh; past +A: 5 BuildAccel at the build rate.
  EXPECT_EQ(rig.tick(pa + 1.0, lam), P::HoldHigh);
  EXPECT_EQ(rig.last.brake_torque, T0);
  EXPECT_EQ(rig.tick(pA + 5.0, 0.10), P::BuildAccel);
  EXPECT_EQ(rig.tick(pA + 5.0, 0.08), P::BuildAccel);
  EXPECT_NEAR(rig.last.brake_torque - T0, 2 * kDt * p.build_rate, 1e-6);
  // Back below +A: 6 HoldHigh; below +a: 7 SlowBuild at the slow rate.
  EXPECT_EQ(rig.tick(pA - 5.0, 0.06), P::HoldHigh);
  T0 = rig.last.brake_torque;
  EXPECT_EQ(rig.tick(pa - 1.0, 0.05), P::SlowBuild);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(rig.tick(-8.0, 0.05), P::SlowBuild);
  EXPECT_NEAR(rig.last.brake_torque - T0, 10 * kDt * p.slow_build_rate, 1e-6);

  // 8: the next deceleration past -a releases at once, below the slip threshold too.
  EXPECT_EQ(rig.tick(-(a + 1.0), 0.07), P::Release);
  EXPECT_EQ(rig.abs.state().cycles, 2);
}

TEST(RuleBasedAbs, ReleaseLastsAtLeastTheMinimumTime) {
  const auto p = rule_params();
  Rig rig(p);
  rig.tick(-8.0, 0.05);
  EXPECT_EQ(rig.tick(-(p.decel_threshold + 1.0), p.slip_threshold + 0.1), AbsCyclePhase::Release);
  const int n = static_cast<int>(std::lround(p.min_release_time / kDt));
  for (int k = 1; k < n; ++k) EXPECT_EQ(rig.tick(0.0, 0.1), AbsCyclePhase::Release) << k;
  EXPECT_EQ(rig.tick(0.0, 0.1), AbsCyclePhase::HoldLow);
}

TEST(RuleBasedAbs, HoldLowReleasesInStepsOnLowFrictionAndRebuildsWhenStable) {
  const auto p = rule_params();
  const int hold = static_cast<int>(std::lround(p.hold_time / kDt));
  Rig rig(p);
  rig.tick(-8.0, 0.05);
  rig.tick(-(p.decel_threshold + 1.0), p.slip_threshold + 0.1);  // 3 Release
  while (rig.abs.state().phase == AbsCyclePhase::Release) rig.tick(-1.0, 0.3);
  ASSERT_EQ(rig.abs.state().phase, AbsCyclePhase::HoldLow);
  // The wheel hardly recovers (no +a) and stays beyond the slip threshold: after
  // hold_time, another release step.
  for (int k = 1; k < hold; ++k) EXPECT_EQ(rig.tick(1.0, 0.3), AbsCyclePhase::HoldLow) << k;
  EXPECT_EQ(rig.tick(1.0, 0.3), AbsCyclePhase::Release);
  EXPECT_EQ(rig.abs.state().cycles, 2);
  // Still decelerating past -a while holding: release at once.
  while (rig.abs.state().phase == AbsCyclePhase::Release) rig.tick(-1.0, 0.3);
  EXPECT_EQ(rig.tick(-(p.decel_threshold + 1.0), 0.3), AbsCyclePhase::Release);
  // A wheel that is stable again without ever reaching +a: slow build after hold_time.
  while (rig.abs.state().phase == AbsCyclePhase::Release) rig.tick(-1.0, 0.1);
  for (int k = 1; k < hold; ++k) EXPECT_EQ(rig.tick(-7.0, 0.05), AbsCyclePhase::HoldLow) << k;
  EXPECT_EQ(rig.tick(-7.0, 0.05), AbsCyclePhase::SlowBuild);
}

TEST(RuleBasedAbs, HoldAfterDecelerationRebuildsSlowlyWhenTheWheelRecovers) {
  const auto p = rule_params();
  Rig rig(p);
  rig.tick(-8.0, 0.05);
  EXPECT_EQ(rig.tick(-(p.decel_threshold + 1.0), 0.05), AbsCyclePhase::HoldDecel);
  EXPECT_EQ(rig.tick(-8.0, 0.05), AbsCyclePhase::SlowBuild);
  // Slip beyond lambda during the initial build releases directly.
  Rig rig2(p);
  EXPECT_EQ(rig2.tick(-8.0, p.slip_threshold + 0.01), AbsCyclePhase::Release);
}

TEST(RuleBasedAbs, TorqueStaysWithinZeroAndTheDriversDemandCappedByTmax) {
  auto p = rule_params();
  p.max_brake_torque = 2000.0;
  RuleBasedAbs c(p);
  Lcg rng;
  double rw = 20.0;
  for (int k = 0; k < 20000; ++k) {
    const double demand = 3000.0 * rng.next();
    rw = std::max(2.0, rw + kDt * (120.0 * rng.next() - 60.0));
    const double s = 0.4 * rng.next();
    const WheelCommand out = c.update(WheelMeasurement{k * kDt, rw / (1.0 - s), rw, demand, 0.0}, kDt);
    EXPECT_GE(out.brake_torque, 0.0);
    EXPECT_LE(out.brake_torque, std::min(demand, p.max_brake_torque));
  }
}

TEST(RuleBasedAbs, InactiveWithoutBrakeDemandOrBelowMinSpeed) {
  auto p = rule_params();
  p.max_brake_torque = 2000.0;
  RuleBasedAbs c(p);
  WheelCommand out = c.update(WheelMeasurement{0.0, 20.0, 15.0, 0.0, 250.0}, kDt);
  EXPECT_EQ(out.phase, Phase::Inactive);
  EXPECT_EQ(out.brake_torque, 0.0);
  EXPECT_EQ(out.slip_ref, 0.0);
  EXPECT_EQ(out.drive_torque, 250.0);
  out = c.update(WheelMeasurement{0.0, 0.5, 0.0, 2500.0, 0.0}, kDt);
  EXPECT_EQ(out.phase, Phase::Inactive);
  EXPECT_EQ(out.brake_torque, 2000.0);
}

TEST(RuleBasedAbs, ResetRestoresTheInitialState) {
  const auto p = rule_params();
  Rig rig(p);
  for (int k = 0; k < 10; ++k) rig.tick(-8.0, 0.05);
  rig.tick(-(p.decel_threshold + 1.0), 0.3);
  ASSERT_NE(rig.abs.state().phase, AbsCyclePhase::Build);
  rig.abs.reset();
  const RuleBasedAbsState s = rig.abs.state(), fresh{};
  EXPECT_EQ(s.phase, fresh.phase);
  EXPECT_EQ(s.torque, fresh.torque);
  EXPECT_EQ(s.time_in_phase, fresh.time_in_phase);
  EXPECT_EQ(s.wheel_accel, fresh.wheel_accel);
  EXPECT_EQ(s.has_prev, fresh.has_prev);
  EXPECT_EQ(s.active, fresh.active);
  EXPECT_EQ(s.cycles, fresh.cycles);
}

// ---------------------------------------------------------- closed loop

// One wheel carrying 400 kg (the paper's quarter car: I = 1.3 kg m^2, r = 0.3 m, the
// paper's tire B, C, D, E = 10, 1.9, 1, 0.97) on mu 0.8 from 20 m/s, a 2500 N m demand
// (2.7 times what the road can hold, r mu F_z = 942 N m), without rolling resistance
// or drag:
//   I dw/dt = -T_b - r F_x,   M dv/dt = F_x,   F_x = -(mu/mu0) F0(s) (the tire's fx),
// semi-implicit Euler at 0.1 ms (stable for the explicit slip down to about 0.3 m/s),
// the controller ticking every 1 ms. The brake cannot spin the wheel backwards.
struct StopResult {
  double locked_time = 0.0;    ///< time with r w < 0.05 v while v > 3 m/s, s
  double max_slip = 0.0;       ///< after the first 0.3 s
  double time_to_3 = 0.0;      ///< time from 20 to 3 m/s, s
  double distance_to_3 = 0.0;  ///< m
};

template <class Controller>
StopResult stop(Controller& c, double mu) {
  tire::LongitudinalParams tire;
  tire.direct = {10.0, 1.9, 1.0, 0.97, 0.0, 0.0};
  const double M = 400.0, I = 1.3, r = 0.3, fz = M * 9.81, h = 1e-4;
  double v = 20.0, w = v / r, t = 0.0;
  WheelCommand cmd;
  StopResult res;
  for (int k = 0; v > 3.0 && t < 10.0; ++k) {
    if (k % 10 == 0) cmd = c.update(WheelMeasurement{t, v, r * w, 2500.0, 0.0}, 10.0 * h);
    const double s = (v - r * w) / std::max(v, r * w);
    const double fx = tire::fx(tire, s, fz, mu);
    w = std::max(0.0, w + h * (-cmd.brake_torque - r * fx) / I);
    v += h * fx / M;
    res.distance_to_3 += h * v;
    t += h;
    if (r * w < 0.05 * v) res.locked_time += h;
    if (t > 0.3) res.max_slip = std::max(res.max_slip, s);
  }
  res.time_to_3 = t;
  return res;
}

TEST(BaselinesClosedLoop, NeitherLocksTheWheelOnMu08From20ms) {
  const double mu = 0.8, g = 9.81;
  Passthrough off(5000.0);
  const StopResult locked = stop(off, mu);
  EXPECT_GT(locked.locked_time, 0.9 * locked.time_to_3);  // the model does lock without ABS

  BangBang bb{BangBangParams{}};
  const StopResult b = stop(bb, mu);
  EXPECT_EQ(b.locked_time, 0.0);
  EXPECT_LT(b.max_slip, 0.9);
  // Mean deceleration: the bang-bang limit cycle swings the slip widely (up to 0.65
  // here; 0.87 mu g measured), so it keeps only part of the peak friction.
  EXPECT_GT((20.0 - 3.0) / b.time_to_3, 0.8 * mu * g);

  RuleBasedAbs rb{RuleBasedAbsParams{}};
  const StopResult q = stop(rb, mu);
  EXPECT_EQ(q.locked_time, 0.0);
  EXPECT_LT(q.max_slip, 0.25);
  EXPECT_GT((20.0 - 3.0) / q.time_to_3, 0.9 * mu * g);
  // And it stops shorter than the locked wheel, which slides at F(1) = 0.91 of the peak.
  EXPECT_LT(q.distance_to_3, locked.distance_to_3);
}

// ------------------------------------------- through a real signal chain (docs/brakes.md)

TEST(RuleBasedAbs, ToothLengthDerivativeIsExactForAPeriodReadingAtConstantDeceleration) {
  // A period-timed ring, exact timer: each edge (every L of travel) gives the mean speed
  // over its tooth interval, L / P_k, held until the next edge; at constant deceleration a
  // that mean is the speed at the interval's middle, and the middles of two successive
  // intervals lie (P_k + P_{k-1}) / 2 apart, so the law's derivative is exactly -a.
  const double L = 0.0406, w0 = 20.0, a = 30.0;
  RuleBasedAbsParams p;
  p.tooth_length = L;
  RuleBasedAbs c(p);
  auto travel = [&](double t) { return w0 * t - 0.5 * a * t * t; };
  auto edge_time = [&](int k) { return (w0 - std::sqrt(w0 * w0 - 2.0 * a * k * L)) / a; };  // travel = k L
  int k = 0;
  double reading = w0, t_prev = 0.0;
  int checked = 0;
  for (int n = 1; n <= 300; ++n) {
    const double t = n * kDt;
    bool fresh = false;
    while (travel(t) >= (k + 1) * L) {
      ++k;
      const double te = edge_time(k);
      reading = L / (te - t_prev);
      t_prev = te;
      fresh = true;
    }
    c.update(WheelMeasurement{t, w0, reading, 0.0, 0.0}, kDt);  // inactive: a_w is kept up to date
    if (fresh && k >= 3) {
      EXPECT_NEAR(c.state().wheel_accel, -a, 1e-6) << "t = " << t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(RuleBasedAbs, ReleaseSlipKeepsReleasingWhileTheSlipStaysAboveIt) {
  // A steady wheel (a_w = 0) at slip 0.5: the cycle releases (s > lambda) and, without the
  // key, ends the release after min_release_time (the deceleration has gone) and holds
  // for hold_time (20 ms) before it releases again; with
  // release_slip 0.3 the release lasts.
  for (bool key : {false, true}) {
    RuleBasedAbsParams p;
    if (key) p.release_slip = 0.3;
    RuleBasedAbs c(p);
    for (int n = 0; n < 20; ++n) c.update(at_slip(20.0, 0.5, 3000.0, n * kDt), kDt);
    EXPECT_EQ(c.state().phase == AbsCyclePhase::Release, key);
  }
}

TEST(Baselines, LatchHandBackStaysOffUntilTheDemandIsReleased) {
  // Below min_speed the law lets go; a (stale) reading back above min_speed re-engages it
  // without the latch, not with it; releasing the pedal re-arms it.
  for (bool latch : {false, true}) {
    BangBangParams pb;
    pb.latch_hand_back = latch;
    RuleBasedAbsParams pr;
    pr.latch_hand_back = latch;
    BangBang b(pb);
    RuleBasedAbs r(pr);
    const WheelMeasurement fast = at_slip(5.0, 0.1, 3000.0), slow = at_slip(0.5, 0.1, 3000.0), off = at_slip(5.0, 0.1, 0.0);
    EXPECT_EQ(b.update(fast, kDt).phase, Phase::Braking);
    EXPECT_EQ(r.update(fast, kDt).phase, Phase::Braking);
    EXPECT_EQ(b.update(slow, kDt).phase, Phase::Inactive);
    EXPECT_EQ(r.update(slow, kDt).phase, Phase::Inactive);
    const Phase want = latch ? Phase::Inactive : Phase::Braking;
    EXPECT_EQ(b.update(fast, kDt).phase, want);
    EXPECT_EQ(r.update(fast, kDt).phase, want);
    EXPECT_EQ(b.update(off, kDt).phase, Phase::Inactive);
    EXPECT_EQ(r.update(off, kDt).phase, Phase::Inactive);
    EXPECT_EQ(b.update(fast, kDt).phase, Phase::Braking);
    EXPECT_EQ(r.update(fast, kDt).phase, Phase::Braking);
  }
}

TEST(BangBang, SpeedErrorReadsTheSlipAsSPlusEOverV) {
  // Slip 0.15 at 2 m/s under s_ref 0.2 builds; with e = 0.2 m/s it reads 0.25 and releases.
  for (bool key : {false, true}) {
    BangBangParams p;
    if (key) p.speed_error = 0.2;
    BangBang c(p);
    c.update(at_slip(2.0, 0.15, 0.0), kDt);  // inactive: T follows the demand (0)
    for (int n = 0; n < 5; ++n) c.update(at_slip(2.0, 0.15, 3000.0), kDt);
    if (key) EXPECT_LT(c.state().valve, 0.0);
    else EXPECT_GT(c.state().valve, 0.0);
  }
}

TEST(BangBang, HoldBandHoldsInsideAndRateSpeedSchedulesR) {
  BangBangParams p;
  p.hold_band = 0.05;
  p.rate_speed = 10.0;
  BangBang c(p);
  c.update(at_slip(5.0, 0.18, 0.0), kDt);
  for (int n = 0; n < 50; ++n) c.update(at_slip(5.0, 0.18, 3000.0), kDt);  // |s - s_ref| = 0.02 <= h
  EXPECT_EQ(c.state().valve, 0.0);
  EXPECT_EQ(c.state().torque, 0.0);
  // Below the band: build at R (5 / 10)^2 = R / 4 (the lag's exact step, as above).
  BangBang d(p);
  d.update(at_slip(5.0, 0.05, 0.0), kDt);
  const int n = 200;
  for (int k = 0; k < n; ++k) d.update(at_slip(5.0, 0.05, 3000.0), kDt);
  const double t = n * kDt, tau = p.hydraulic_lag;
  EXPECT_NEAR(d.state().torque, 0.25 * p.torque_rate * (t - tau * (1.0 - std::exp(-t / tau))), 1e-6);
}

}  // namespace
}  // namespace tl::ctrl
