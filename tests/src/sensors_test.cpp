// The signal chain (docs/sensors.md): a toothed ring against its closed forms, the
// inertial sensors' specific force, the reference-speed estimators, the ECU delay,
// seeded determinism.
#include "tractionlab/sim/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "run_capture.hpp"
#include "tractionlab/sim/simulation.hpp"

namespace tl {
namespace {

constexpr double kPi = std::numbers::pi;

// A ring turning at a constant rate from angle 0 at t = 0, sampled every dt.
struct Spin {
  double omega, dt;
  double angle(long k) const { return omega * dt * static_cast<double>(k); }
};

TEST(ToothedRing, PeriodMeasurementIsExactAtConstantSpeedWithAnExactTimer) {
  WheelSensorSpec w;
  w.teeth = 48;
  w.timer = 0.0;
  w.min_speed = 0.0;
  const double r = 0.3, dt = 1e-3;
  const Spin sp{50.0, dt};  // 15 m/s, an edge every 2 pi / (48 x 50) = 2.618 ms
  ToothedRing ring(w, r, dt, 1);
  ring.start(0.0, 0.0, 0.0);
  EXPECT_EQ(ring.raw(), 0.0);  // at rest before t = 0: no edge, no reading
  for (long k = 1; k <= 100; ++k) ring.sample(dt * static_cast<double>(k), sp.angle(k));
  // Edges every pitch / omega; the period between two interpolated edges is pitch / omega.
  EXPECT_EQ(ring.edges(), static_cast<long>(std::floor(50.0 * 0.1 / (2 * kPi / 48))));
  EXPECT_NEAR(ring.raw(), 50.0 * r, 1e-9);
}

TEST(ToothedRing, PeriodOnATimerIsPitchOverAWholeNumberOfTicks) {
  WheelSensorSpec w;
  w.teeth = 48;
  w.timer = 1e-4;  // a coarse timer to make the quantisation visible
  w.min_speed = 0.0;
  const double r = 0.3, dt = 1e-3, omega = 50.0;
  const double pitch = 2 * kPi / 48, period = pitch / omega;  // 2.618 ms = 26.18 ticks
  ToothedRing ring(w, r, dt, 1);
  ring.start(0.0, 0.0, 0.0);
  const Spin sp{omega, dt};
  for (long k = 1; k <= 200; ++k) {
    ring.sample(dt * static_cast<double>(k), sp.angle(k));
    if (ring.edges() < 2) continue;
    // The reading is r pitch / (n tau) with n = floor(P / tau) or ceil(P / tau).
    const double n = r * pitch / (ring.raw() * w.timer);
    EXPECT_NEAR(n, std::round(n), 1e-6);
    EXPECT_TRUE(std::round(n) == std::floor(period / w.timer) || std::round(n) == std::ceil(period / w.timer)) << n;
  }
}

TEST(ToothedRing, CountingWindowGivesFloorOfTheTeethPassed) {
  WheelSensorSpec w;
  w.teeth = 48;
  w.method = WheelSensing::Count;
  w.window = 0.005;
  w.min_speed = 0.0;
  const double r = 0.3, dt = 1e-3, omega = 37.0;
  const double pitch = 2 * kPi / 48, T = 0.005;
  ToothedRing ring(w, r, dt, 1);
  ring.start(0.0, 0.0, omega);
  const Spin sp{omega, dt};
  for (long k = 1; k <= 100; ++k) {
    ring.sample(dt * static_cast<double>(k), sp.angle(k));
    if (k % 5 != 0) continue;
    // Window j ends at t = j T: n = floor(theta(jT) / pitch) - floor(theta((j-1)T) / pitch).
    const double n = std::floor(sp.angle(k) / pitch) - std::floor(sp.angle(k - 5) / pitch);
    EXPECT_NEAR(ring.raw(), n * pitch * r / T, 1e-12) << k;
  }
  // The first window alone: floor(omega T N / (2 pi)) teeth.
  ToothedRing first(w, r, dt, 1);
  first.start(0.0, 0.0, omega);
  for (long k = 1; k <= 5; ++k) first.sample(dt * static_cast<double>(k), sp.angle(k));
  EXPECT_NEAR(first.raw(), std::floor(omega * T * 48 / (2 * kPi)) * pitch * r / T, 1e-12);
}

TEST(ToothedRing, DropsOutBelowItsMinimumSpeedAndDecaysOnALockedWheel) {
  WheelSensorSpec w;
  w.timer = 0.0;
  w.min_speed = 1.0;
  const double r = 0.3, dt = 1e-3;
  ToothedRing slow(w, r, dt, 1);
  slow.start(0.0, 0.0, 3.0);  // 0.9 m/s < 1 m/s
  EXPECT_EQ(slow.raw(), 0.0);
  // A wheel at 10 m/s that locks at t = 0.05 s: the reading is bounded by
  // pitch r / (t - t_edge), and is 0 once that bound is below min_speed.
  ToothedRing lock(w, r, dt, 1);
  lock.start(0.0, 0.0, 10.0 / r);
  double angle = 0.0;
  for (long k = 1; k <= 400; ++k) {
    if (k <= 50) angle += 10.0 / r * dt;
    lock.sample(dt * static_cast<double>(k), angle);
    if (k == 50) {
      EXPECT_NEAR(lock.raw(), 10.0, 1e-9);
    }
  }
  // The bound pitch r / (t - t_edge) falls below 1 m/s after 2 pi 0.3 / 48 / 1 = 39 ms.
  EXPECT_EQ(lock.raw(), 0.0);
}

TEST(ToothedRing, DelayNoiseAndRadiusError) {
  WheelSensorSpec w;
  w.timer = 0.0;
  w.min_speed = 0.0;
  w.radius_error = 0.02;
  w.delay = 0.003;
  const double r = 0.3, dt = 1e-3;
  // The ring converts with the ECU's radius r (1 + radius_error) (SensorChain passes it).
  ToothedRing ring(w, r * (1.0 + w.radius_error), dt, 1);
  ring.start(0.0, 0.0, 40.0);
  std::vector<double> raw;
  double angle = 0.0, omega = 40.0;
  for (long k = 1; k <= 300; ++k) {
    omega += 0.2;  // accelerating: the reading changes edge to edge
    angle += omega * dt;
    ring.sample(dt * static_cast<double>(k), angle);
    raw.push_back(ring.raw());
    if (k > 3) {
      EXPECT_EQ(ring.speed(), raw[static_cast<std::size_t>(k - 4)]);
    }
  }
  // The reading is (1 + e) r omega, omega the mean between the last two edges (at most
  // 2 steps old at 100 rad/s: 0.2 rad/s a step).
  EXPECT_NEAR(ring.raw(), 1.02 * r * omega, 1.02 * r * 0.2 * 3);
  // Noise: zero-mean, the set rms, drawn per new reading.
  w.delay = 0.0;
  w.radius_error = 0.0;
  w.noise = 0.1;
  ToothedRing noisy(w, r, dt, 7);
  noisy.start(0.0, 0.0, 40.0);
  double s1 = 0.0, s2 = 0.0;
  long n = 0;
  angle = 0.0;
  long last_edges = 0;
  for (long k = 1; k <= 200000; ++k) {
    angle += 40.0 * dt;
    noisy.sample(dt * static_cast<double>(k), angle);
    if (noisy.edges() == last_edges) continue;
    last_edges = noisy.edges();
    const double e = noisy.raw() - 12.0;
    s1 += e;
    s2 += e * e;
    ++n;
  }
  EXPECT_NEAR(s1 / static_cast<double>(n), 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(s2 / static_cast<double>(n)), 0.1, 0.003);
}

TEST(Rng, SameSeedSameNumbersOtherSeedOthersAndUnitNormals) {
  Rng a(stream_seed(5, 0)), b(stream_seed(5, 0)), c(stream_seed(6, 0)), d(stream_seed(5, 1));
  bool differ_c = false, differ_d = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differ_c = differ_c || x != c.normal();
    differ_d = differ_d || x != d.normal();
  }
  EXPECT_TRUE(differ_c);
  EXPECT_TRUE(differ_d);
  Rng g(stream_seed(1, 0));
  double s1 = 0.0, s2 = 0.0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double x = g.normal();
    s1 += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.005);       // 3.2 sigma of the mean (1 / sqrt(n) = 0.0016)
  EXPECT_NEAR(s2 / n, 1.0, 0.008);       // 3.6 sigma of the variance (sqrt(2 / n) = 0.0022)
}

TEST(SpecificForce, AccelerometerSeesGravityThroughPitchAndRoll) {
  double fx = 0.0, fy = 0.0;
  specific_force({1, 0, 0, 0}, -8.0, 1.5, 9.81, fx, fy);
  EXPECT_DOUBLE_EQ(fx, -8.0);
  EXPECT_DOUBLE_EQ(fy, 1.5);
  // Nose down by theta (a rotation about +y by +theta takes x to (cos, 0, -sin)):
  // the accelerometer reads a_x - g sin(theta), the braking looks harder.
  const double th = 0.03;
  specific_force({std::cos(th / 2), 0, std::sin(th / 2), 0}, -8.0, 0.0, 9.81, fx, fy);
  EXPECT_NEAR(fx, -8.0 - 9.81 * std::sin(th), 1e-12);
  // Right side down by phi (rotation about +x by +phi lifts y: y -> (0, cos, sin)): a_y + g sin(phi).
  specific_force({std::cos(th / 2), std::sin(th / 2), 0, 0}, 0.0, 2.0, 9.81, fx, fy);
  EXPECT_NEAR(fy, 2.0 + 9.81 * std::sin(th), 1e-12);
  // At rest on a 10 % up-grade (nose up by atan 0.1): f_x = +g sin(atan 0.1).
  const double gr = std::atan(0.1);
  specific_force({std::cos(-gr / 2), 0, std::sin(-gr / 2), 0}, 0.0, 0.0, 9.81, fx, fy);
  EXPECT_NEAR(fx, 9.81 * 0.1 / std::sqrt(1.01), 1e-12);
}

TEST(SpeedEstimator, SelectHighFallsAtMostAtItsDecelerationLimit) {
  EstimatorSpec e;
  e.type = SpeedEstimator::SelectHigh;
  e.decel_limit = 10.0;
  e.accel_limit = 4.0;
  SpeedEstimatorState est(e);
  const double dt = 1e-3;
  est.update({20.0, 20.0}, 0.0, false, false, dt);
  EXPECT_EQ(est.value(), 20.0);
  // Both wheels dip to 15 m/s in an ABS cycle: the estimate falls 10 m/s^2, no faster.
  for (int k = 1; k <= 600; ++k) {
    est.update({15.0, 14.0}, 0.0, true, false, dt);
    EXPECT_NEAR(est.value(), std::max(15.0, 20.0 - 10.0 * dt * k), 1e-9);
  }
  // A wheel back at 19 m/s: the estimate rises at 4 m/s^2, no faster.
  for (int k = 1; k <= 100; ++k) {
    est.update({19.0, 14.0}, 0.0, true, false, dt);
    EXPECT_NEAR(est.value(), 15.0 + 4.0 * dt * k, 1e-9);
  }
}

TEST(SpeedEstimator, FusionIntegratesTheAccelerometerThroughWheelDipsAndLearnsItsOffset) {
  EstimatorSpec e;
  e.type = SpeedEstimator::Fusion;
  SpeedEstimatorState est(e);
  const double dt = 1e-3, a = -8.0;
  double v = 25.0;
  est.update({v}, a, false, false, dt);
  // ABS regulating, the wheel 10 % slower than the vehicle: the estimate is v itself
  // (the accelerometer integrated), the slow wheel does not pull it down.
  for (int k = 0; k < 1000; ++k) {
    v += a * dt;
    est.update({0.9 * v}, a, true, false, dt);
  }
  EXPECT_NEAR(est.value(), v, 1e-9);
  // A wheel faster than the estimate (a released wheel at the vehicle's speed) pulls it
  // up with the catch_up time constant, but never faster than rise_limit.
  SpeedEstimatorState slow(e);
  slow.update({10.0}, 0.0, true, false, dt);
  for (int k = 0; k < 200; ++k) slow.update({11.0}, 0.0, true, false, dt);
  // The first 19 steps the wheel is not yet confirmed (confirm = 20 ms), then 181 steps at rise_limit.
  EXPECT_NEAR(slow.value(), 10.0 + e.rise_limit * dt * 181.0, 1e-9);
  EstimatorSpec fast_spec = e;
  fast_spec.rise_limit = 1000.0;
  SpeedEstimatorState low(fast_spec);
  low.update({10.0}, 0.0, true, false, dt);
  for (int k = 0; k < 200; ++k) low.update({11.0}, 0.0, true, false, dt);
  EXPECT_NEAR(low.value(), 11.0, 1e-3);  // 10 time constants of 0.02 s: (1 - 0.05)^200 = 3.5e-5
  // Rolling freely at constant speed, the accelerometer off by +0.3 m/s^2: the observer learns it.
  SpeedEstimatorState bias(e);
  for (int k = 0; k < 20000; ++k) bias.update({20.0}, 0.3, false, false, dt);
  EXPECT_NEAR(bias.bias(), 0.3, 1e-6);
  EXPECT_NEAR(bias.value(), 20.0, 1e-6);
}

TEST(ToothedRing, APeriodReadingIsTheSpeedAtTheMiddleOfItsInterval) {
  // Constant deceleration: the mean speed over a tooth interval is the speed at its middle,
  // so reading + alpha r age is the speed now (to the linear interpolation of the edge
  // inside a step, O(alpha dt^2)), however old the reading is.
  WheelSensorSpec w;
  w.timer = 0.0;
  w.min_speed = 0.0;
  const double r = 0.3, dt = 1e-5, w0 = 60.0, alpha = -40.0;
  ToothedRing ring(w, r, dt, 1);
  ring.start(0.0, 0.0, w0);
  double worst = 0.0, oldest = 0.0;
  for (long k = 1; k <= 100000; ++k) {
    const double t = dt * static_cast<double>(k);
    ring.sample(t, w0 * t + 0.5 * alpha * t * t);
    if (ring.edges() < 2) continue;
    worst = std::max(worst, std::abs(ring.speed() + alpha * r * ring.age() - r * (w0 + alpha * t)));
    oldest = std::max(oldest, ring.age());
  }
  EXPECT_LT(worst, 1e-6);
  // Without it the reading lags: at 20 rad/s a tooth takes 6.5 ms, the reading is up to
  // 1.5 of them old: 0.4 m/s behind at 12 m/s^2.
  EXPECT_GT(oldest, 1.4 * (2.0 * kPi / 48.0) / 20.0);
  // A delay and the ECU's low-pass add their own lag to the age.
  WheelSensorSpec d = w;
  d.delay = 0.002;
  d.filter = 0.01;
  ToothedRing late(d, r, 1e-3, 1), now(w, r, 1e-3, 1);
  late.start(0.0, 0.0, w0);
  now.start(0.0, 0.0, w0);
  std::vector<double> ages;
  for (long k = 1; k <= 100; ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    late.sample(t, w0 * t);
    now.sample(t, w0 * t);
    ages.push_back(now.age());
    // The delayed ring shows the undelayed reading of 2 steps ago: its age then, plus the
    // 2 ms since, plus the filter's 10 ms.
    if (k > 2) {
      EXPECT_NEAR(late.age(), ages[static_cast<std::size_t>(k - 3)] + 0.002 + 0.01, 1e-12) << k;
    }
  }
  EXPECT_GT(now.edges(), 10);
}

// Steady braking with a known accelerometer offset: the car decelerates at a constant
// a, every wheel rolls at a constant slip s (w = (1 - s) v), the accelerometer reads
// a + b. No law regulates. Closed forms: before the anchor the estimate is the
// accelerometer integrated, v_ref = v + b t; once anchored to a wheel with ratio r0,
// it converges to w / r0 = c v with c = (1 - s) / r0, and the offset estimate to the
// b that makes the integrated accelerometer decelerate at c a: b_hat = b + a (1 - c).
TEST(SpeedEstimator, SteadyBrakingAnchorsToAWheelInStableSlipAndLearnsTheOffset) {
  EstimatorSpec e;
  const double dt = 1e-3, a = -5.0, b = 0.05, s = 0.03;
  SpeedEstimatorState est(e);
  double v = 27.0;
  est.update({v, v}, {0.0, 0.0}, 0.0, false, false, false, dt);
  double t_anchor = -1.0;
  for (long k = 1; k <= 5000; ++k) {
    v += a * dt;
    const double t = dt * static_cast<double>(k);
    est.update({(1.0 - s) * v, (1.0 - 2.0 * s) * v}, {0.0, 0.0}, a + b, true, false, false, dt);
    if (t_anchor < 0.0 && est.anchor() >= 0) t_anchor = t;
    if (t_anchor < 0.0) {
      EXPECT_NEAR(est.value(), v + b * t, 1e-9) << t;  // the accelerometer integrated
    }
  }
  // It anchors to the faster wheel once its ratio has held stable_band for anchor_time.
  ASSERT_EQ(est.anchor(), 0);
  EXPECT_GE(t_anchor, e.anchor_time - 1e-9);
  EXPECT_LT(t_anchor, e.anchor_time + 0.05);
  const double c = (1.0 - s) / est.anchor_ratio();
  // r0 is the wheel's ratio to the estimate then (its 0.1 s mean, which lags the ratio's
  // own drift b t / v): within b t_anchor / v of (1 - s).
  EXPECT_NEAR(c, 1.0, 1.2 * b * t_anchor / 25.0);
  // 4.7 s after anchoring (10 time constants of the 0.5 Hz, damping 0.7 loop).
  EXPECT_NEAR(est.value() / v, c, 2e-5);
  EXPECT_NEAR(est.bias(), b + a * (1.0 - c), 2e-4);
  EXPECT_LT(std::abs(est.value() / v - 1.0), 1e-3);  // issue 12: within 1 % in steady braking
  // Without the anchor (anchor_slip 0) the offset integrates: b t over the 5 s.
  EstimatorSpec off = e;
  off.anchor_slip = 0.0;
  SpeedEstimatorState drift(off);
  double v2 = 27.0;
  drift.update({v2, v2}, {0.0, 0.0}, 0.0, false, false, false, dt);
  for (long k = 1; k <= 5000; ++k) {
    v2 += a * dt;
    drift.update({(1.0 - s) * v2, (1.0 - 2.0 * s) * v2}, {0.0, 0.0}, a + b, true, false, false, dt);
  }
  EXPECT_NEAR(drift.value() - v2, b * 5.0, 1e-9);
  // A law regulating (ABS): its wheel's slip is not the brake force's steady answer: no anchor.
  SpeedEstimatorState abs(e);
  abs.update({27.0}, {0.0}, 0.0, false, false, false, dt);
  for (long k = 1; k <= 2000; ++k) abs.update({0.97 * 27.0}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_EQ(abs.anchor(), -1);
}

TEST(SpeedEstimator, AWheelAboveTheEstimateRaisesItOnlyOnceConfirmed) {
  EstimatorSpec e;
  e.rise_limit = 1000.0;
  const double dt = 1e-3;
  // A 15 ms spike 1 m/s above (a released wheel overshooting on the tire's compliance),
  // shorter than `confirm` (20 ms): the estimate stays the accelerometer integrated.
  SpeedEstimatorState est(e);
  est.update({10.0}, {0.0}, 0.0, false, false, false, dt);
  for (int k = 0; k < 15; ++k) est.update({11.0}, {0.0}, 0.0, true, false, true, dt);
  for (int k = 0; k < 50; ++k) est.update({9.0}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_EQ(est.value(), 10.0);
  // Held above for longer: from the 20th step it raises the estimate with catch_up
  // (20 ms) toward its smallest excess of the streak.
  for (int k = 0; k < 19; ++k) est.update({11.0}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_EQ(est.value(), 10.0);
  est.update({11.0}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_NEAR(est.value(), 10.0 + 1.0 * dt / e.catch_up, 1e-12);
  for (int k = 0; k < 300; ++k) est.update({11.0}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_NEAR(est.value(), 11.0, 1e-3);
  // An old reading is brought to now: 30 ms old while decelerating at 5 m/s^2 it stands
  // for 0.15 m/s less; rolling freely the estimate settles on the speed now.
  SpeedEstimatorState aged(e);
  double v = 20.0;
  aged.update({v}, {0.0}, 0.0, false, false, false, dt);
  for (int k = 0; k < 3000; ++k) {  // 3 s: from 20 to 5 m/s
    v -= 5.0 * dt;
    aged.update({v + 5.0 * 0.03}, {0.03}, -5.0, false, false, false, dt);
  }
  EXPECT_NEAR(aged.value(), v, 1e-3);
}

// ------------------------------------------------------------ whole runs

using test::run;
using test::RunOut;
using test::scenario_path;

TEST(SensorChain, SameSeedSameBytesOtherSeedOtherBytes) {
  const std::vector<std::string> noisy = {"sensors.wheel.noise=0.05", "sensors.accel.noise=0.05", "sim.duration=0.6"};
  std::vector<std::string> s1 = noisy, s2 = noisy;
  s1.push_back("sensors.seed=11");
  s2.push_back("sensors.seed=12");
  const RunOut a = run("sensors/paper-48-teeth.yaml", s1), b = run("sensors/paper-48-teeth.yaml", s1);
  const RunOut c = run("sensors/paper-48-teeth.yaml", s2);
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_NE(a.csv, c.csv);
  // The sensed columns are there, and only with a sensors: section.
  EXPECT_NE(a.csv.substr(0, a.csv.find('\n')).find(",v_ref,ax_sensed,w0_speed_sensed,w0_slip_sensed"), std::string::npos);
  const RunOut ideal = run("paper/elhadri-braking.yaml", {"sim.duration=0.1"});
  EXPECT_EQ(ideal.csv.substr(0, ideal.csv.find('\n')).find("sensed"), std::string::npos);
  EXPECT_FALSE(ideal.result.metrics.at("vref_max_error").has_value());
  EXPECT_TRUE(a.result.metrics.at("vref_max_error").has_value());
}

TEST(SensorChain, ControllersReadTheEstimateNotTheTrueSpeed) {
  // A 5 % radius error: the sensed wheel speed is 5 % high, and so is the estimate built
  // from it while no law regulates; the controller sees it (not the true v).
  const Scenario sc = load_scenario(scenario_path("sensors/paper-48-teeth.yaml"),
                                    {parse_override("sensors.wheel.radius_error=0.05"), parse_override("sim.duration=0.05")});
  Simulation sim(sc, nullptr);
  for (int k = 0; k < 20; ++k) sim.step();
  ASSERT_NE(sim.sensors(), nullptr);
  EXPECT_NEAR(sim.sensors()->wheel_speed(0), 1.05 * sim.state().wheels[0].speed, 0.01 * sim.state().wheels[0].speed);
  EXPECT_GT(sim.sensors()->v_ref(), 1.03 * sim.state().v);
}

TEST(SensorKeys, PeriodsAreWholeStepsAndOnlyWhereTheyApply) {
  const std::string paper = scenario_path("paper/elhadri-braking.yaml");
  // Without a sensors: section (or with period measurement) the counting window is not checked.
  EXPECT_NO_THROW(load_scenario(paper, {parse_override("sim.dt=0.002"), parse_override("controller.rate=500")}));
  EXPECT_NO_THROW(load_scenario(scenario_path("sensors/paper-48-teeth.yaml"), {parse_override("sim.dt=0.002"), parse_override("controller.rate=500")}));
  // Counting in a 5 ms window at 2 ms steps, a 1.5 ms delay at 1 ms: refused, at the key.
  EXPECT_THROW(load_scenario(scenario_path("sensors/paper-48-teeth.yaml"),
                             {parse_override("sim.dt=0.002"), parse_override("controller.rate=500"), parse_override("sensors.wheel.method=count")}),
               ScenarioError);
  EXPECT_THROW(load_scenario(paper, {parse_override("controller.delay=0.0015")}), ScenarioError);
  EXPECT_THROW(load_scenario(scenario_path("sensors/paper-48-teeth.yaml"), {parse_override("sensors.accel.delay=0.0015")}), ScenarioError);
}

TEST(SensorKeys, LateralAndYawSensorsAreCarOnly) {
  // The quarter car has no lateral or yaw motion: its sensors: section refuses them by name.
  for (const char* key : {"sensors.lateral.noise=0.05", "sensors.yaw_rate.bias=0.001"}) {
    try {
      load_scenario(scenario_path("sensors/paper-48-teeth.yaml"), {parse_override(key)});
      ADD_FAILURE() << key << " accepted on the quarter car";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("is for vehicle.model: car (the quarter car has no lateral or yaw motion)"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(load_scenario(scenario_path("sensors/car-dry-bang-bang.yaml"), {parse_override("sensors.yaw_rate.bias=0.001")}));
}

TEST(SpeedEstimator, PitchModelFollowsTheSecondOrderPitchAndReadsTheTrueDeceleration) {
  // The body's pitch theta'' = wn^2 (-k (a + d) - theta) - 2 zeta wn theta' with d the coasting
  // share that does not pitch it; the accelerometer reads f = a - g theta. Fed that f (the
  // plant integrated here with the same semi-implicit Euler), the estimator's pitch is the
  // plant's and its acceleration the true one, through the step's transient and after it.
  EstimatorSpec e;
  e.pitch_gradient = 4.8e-3;
  e.pitch_frequency = 1.35;
  e.pitch_damping = 0.36;
  e.coast_rolling = 0.05;
  e.coast_drag = 3e-4;
  const double dt = 1e-3, g = 9.81, wn = 2.0 * std::numbers::pi * 1.35;
  SpeedEstimatorState est(e);
  double v = 25.0, th = 0.0, thd = 0.0;
  est.update({v}, {0.0}, 0.0, false, false, false, dt);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double a = k < 200 ? -8.0 * k / 200.0 : -8.0;  // a 0.2 s ramp to 8 m/s^2
    // the plant's pitch, driven by this tick's true acceleration, as the estimator drives its own
    const double f = a - g * th;
    const double d = e.coast_rolling + e.coast_drag * est.value() * est.value();
    thd += dt * (wn * wn * (-e.pitch_gradient * (a + d) - th) - 2.0 * e.pitch_damping * wn * thd);
    th += dt * thd;
    v += a * dt;
    const double before = est.value();
    est.update({0.85 * v}, {0.0}, f, true, false, true, dt);  // ABS: the wheel below, no correction
    worst = std::max(worst, std::abs((est.value() - before) / dt - a));
    EXPECT_NEAR(est.pitch(), th, 1e-12) << k;
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(est.value(), v, 1e-8);
  // In steady deceleration the pitch settles on the static k (a + d): 2.7 deg at 1 g less the coasting share.
  const double d = e.coast_rolling + e.coast_drag * v * v;
  EXPECT_NEAR(est.pitch(), -e.pitch_gradient * (-8.0 + d), 5e-5);
  // Without the dynamics (pitch_frequency 0) the static form reads f = a + g k (a + d) exactly.
  EstimatorSpec s = e;
  s.pitch_frequency = 0.0;
  SpeedEstimatorState st(s);
  st.update({20.0}, {0.0}, 0.0, false, false, false, dt);
  const double d20 = s.coast_rolling + s.coast_drag * 20.0 * 20.0;
  st.update({10.0}, {0.0}, -5.0 + g * s.pitch_gradient * (-5.0 + d20), true, false, true, dt);
  EXPECT_NEAR(st.value(), 20.0 - 5.0 * dt, 1e-12);
}

TEST(SpeedEstimator, PitchModelWithTheSuspensionLineAndTheTiltedAccelerometer) {
  // pitch_spring_share s, pitch_load_balance e: the springs slide along the body's z axis, which
  // pitches by theta, so each also takes H theta of the horizontal force through its joint; the
  // pitch stiffens by 1 + k s A (A / g + e), A = -a (docs/sensors.md, "The pitch model, derived"):
  //   theta'' = wn^2 (-k (a + d) - (1 + k s A (A / g + e)) theta) - 2 zeta wn theta'.
  // pitch_tilt: the accelerometer's axis pitches with the body, f = a cos theta - g sin theta.
  // Fed that f, the estimator's pitch is this plant's and its acceleration the true one.
  EstimatorSpec e;
  e.pitch_gradient = 4.98e-3;
  e.pitch_frequency = 1.32;
  e.pitch_damping = 0.37;
  e.coast_rolling = 0.0553;
  e.coast_drag = 3.03e-4;
  e.pitch_spring_share = 0.906;
  e.pitch_load_balance = 0.273;
  e.pitch_tilt = true;
  const double dt = 1e-3, g = 9.81, wn = 2.0 * std::numbers::pi * 1.32;
  SpeedEstimatorState est(e);
  double v = 40.0, th = 0.0, thd = 0.0;  // 40 m/s: still 10 m/s after the 3.5 s at 0.9 g
  est.update({v}, {0.0}, 0.0, false, false, false, dt);
  double worst = 0.0;
  for (int k = 0; k < 3500; ++k) {
    const double a = k < 200 ? -8.8 * k / 200.0 : -8.8;  // a 0.2 s ramp to 0.9 g
    const double f = a * std::cos(th) - g * std::sin(th);
    const double d = e.coast_rolling + e.coast_drag * est.value() * est.value();
    const double stiff = 1.0 + e.pitch_gradient * e.pitch_spring_share * -a * (-a / g + e.pitch_load_balance);
    thd += dt * (wn * wn * (-e.pitch_gradient * (a + d) - stiff * th) - 2.0 * e.pitch_damping * wn * thd);
    th += dt * thd;
    v += a * dt;
    const double before = est.value();
    est.update({0.85 * v}, {0.0}, f, true, false, true, dt);
    worst = std::max(worst, std::abs((est.value() - before) / dt - a));
    EXPECT_NEAR(est.pitch(), th, 1e-12) << k;
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(est.value(), v, 1e-8);
  // Settled at 0.9 g: the static pitch k (A - d) / (1 + k s A (A / g + e)), A = 8.8: the
  // stiffening is 4.98e-3 x 0.906 x 8.8 x (0.897 + 0.273) = 4.65 %, the pitch 4.76e-3 rad per m/s^2
  // (within 5e-5 rad: d = coast_drag v^2 falls as the car slows and the pitch lags it; the
  // stiffening itself is 1.9e-3 rad).
  const double d = e.coast_rolling + e.coast_drag * v * v;
  const double q = 4.98e-3 * 0.906 * 8.8 * (8.8 / 9.81 + 0.273);
  EXPECT_NEAR(q, 0.0465, 5e-4);
  EXPECT_NEAR(est.pitch(), 4.98e-3 * (8.8 - d) / (1.0 + q), 5e-5);
  // Without the two terms the same accelerometer reads light: the estimate runs high.
  EstimatorSpec off = e;
  off.pitch_spring_share = 0.0;
  off.pitch_tilt = false;
  SpeedEstimatorState plain(off);
  plain.update({25.0}, {0.0}, 0.0, false, false, false, dt);
  th = thd = 0.0;
  v = 25.0;
  for (int k = 0; k < 2000; ++k) {
    const double a = k < 200 ? -8.8 * k / 200.0 : -8.8;
    const double f = a * std::cos(th) - g * std::sin(th);
    const double dd = e.coast_rolling + e.coast_drag * plain.value() * plain.value();
    const double stiff = 1.0 + e.pitch_gradient * e.pitch_spring_share * -a * (-a / g + e.pitch_load_balance);
    thd += dt * (wn * wn * (-e.pitch_gradient * (a + dd) - stiff * th) - 2.0 * e.pitch_damping * wn * thd);
    th += dt * thd;
    v += a * dt;
    plain.update({0.85 * v}, {0.0}, f, true, false, true, dt);
  }
  EXPECT_GT(plain.value() - v, 0.02);  // about (g k q / (1 + q) + A theta^2 / 2) t: tens of mm/s in 2 s
}

TEST(SpeedEstimator, ConfirmationLastsTheTravelAtLowSpeed) {
  // confirm_travel 0.3 m at 2 m/s: 150 ms, longer than confirm (20 ms); at 20 m/s 15 ms, so
  // confirm's 20 ms holds.
  EstimatorSpec e;
  e.rise_limit = 1000.0;
  e.confirm_travel = 0.3;
  const double dt = 1e-3;
  SpeedEstimatorState slow(e);
  slow.update({2.0}, {0.0}, 0.0, false, false, false, dt);
  for (int k = 0; k < 148; ++k) slow.update({2.5}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_EQ(slow.value(), 2.0);  // 148 ms above: not yet (0.3 / 2 = 150 ms, less half a tick)
  slow.update({2.5}, {0.0}, 0.0, true, false, true, dt);
  slow.update({2.5}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_GT(slow.value(), 2.0);
  SpeedEstimatorState fast(e);
  fast.update({20.0}, {0.0}, 0.0, false, false, false, dt);
  for (int k = 0; k < 19; ++k) fast.update({21.0}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_EQ(fast.value(), 20.0);
  fast.update({21.0}, {0.0}, 0.0, true, false, true, dt);
  EXPECT_NEAR(fast.value(), 20.0 + 1.0 * dt / e.catch_up, 1e-12);
}

TEST(Ecu, ComputationDelayHoldsEachCommandForItsDelay) {
  // No law (passthrough): the applied brake command is the driver's demand of delay ago.
  const Scenario sc = load_scenario(scenario_path("paper/elhadri-braking.yaml"),
                                    {parse_override("controller.type=none"), parse_override("controller.delay=0.004"),
                                     parse_override("controller.rate=500"), parse_override("sim.duration=0.3"),
                                     parse_override("driver.brake_torque=[[0, 0], [0.2, 1000]]")});
  Simulation sim(sc, nullptr);
  std::vector<double> demand;
  for (int k = 0; k < 250; ++k) {
    const long step = k;
    // The command computed at the tick of step j (j even: 500 Hz at 1 ms) acts from step j + 4.
    demand.push_back(std::clamp(1000.0 * (0.001 * static_cast<double>(step)) / 0.2, 0.0, 1000.0));
    sim.step();
    const long acting_tick = step - 4 >= 0 ? ((step - 4) / 2) * 2 : -1;
    const double expect = acting_tick >= 0 ? demand[static_cast<std::size_t>(acting_tick)] : 0.0;
    EXPECT_NEAR(sim.command(0).brake_torque, expect, 1e-6) << "step " << step;
  }
}

TEST(SpeedEstimator, RollFitTakesTheOffsetAndTheSpeedAtThePedalFromTheLeastSquaresLine) {
  // Coasting at a = -0.33 m/s^2, the accelerometer off by b = 0.02 m/s^2, the fastest wheel
  // rolling with the slip s of its rolling resistance, 2 s of rolling and then ABS braking
  // (the wheel 10 % slow: no information).
  const double dt = 1e-3, a = -0.33, b = 0.02, s = 7.2e-4, v0 = 27.7;
  auto run = [&](const EstimatorSpec& spec, double noise, SpeedEstimatorState& est, double& v_pedal,
                 double& b_fit_independent) {
    Rng rng(7);
    const long n_roll = 2000, window = std::lround(spec.roll_fit / dt);
    std::vector<double> ys;  // y_k = w_k / (1 - s) - A_k, the test's own least squares
    double acc = 0.0;
    est.update({(1.0 - s) * v0}, {0.0}, a + b, false, false, false, dt);
    for (long k = 1; k <= n_roll + 1000; ++k) {
      const double v = v0 + a * dt * static_cast<double>(k);
      const double f = a + b + noise * rng.normal();
      const bool braking = k > n_roll;
      est.update({braking ? 0.9 * v : (1.0 - s) * v}, {0.0}, f, braking, false, braking, dt);
      if (!braking) {
        acc += f * dt;
        ys.push_back((1.0 - s) * v / (1.0 - s) - acc);
      }
      if (k == n_roll + 1) v_pedal = v;
    }
    // Two-pass least squares over the last `window` samples of the roll: slope per tick.
    if (window > 1 && static_cast<std::size_t>(window) <= ys.size()) {
      const std::size_t n = static_cast<std::size_t>(window), first = ys.size() - n;
      double mk = 0.0, my = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        mk += static_cast<double>(j) / static_cast<double>(n);
        my += ys[first + j] / static_cast<double>(n);
      }
      double sxy = 0.0, sxx = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        sxy += (static_cast<double>(j) - mk) * (ys[first + j] - my);
        sxx += (static_cast<double>(j) - mk) * (static_cast<double>(j) - mk);
      }
      b_fit_independent = -sxy / sxx / dt;
    }
  };
  EstimatorSpec e;
  e.roll_fit = 1.5;
  e.roll_slip = s;
  {
    // Exact signals: the line is exact, and so are the offset and the speed after the pedal.
    SpeedEstimatorState est(e);
    double v_pedal = 0.0, b_ls = 0.0;
    run(e, 0.0, est, v_pedal, b_ls);
    EXPECT_NEAR(est.bias(), b, 1e-9);
    EXPECT_NEAR(b_ls, b, 1e-9);
    EXPECT_NEAR(est.value(), v0 + a * 3.0, 1e-8);  // 1 s of ABS: the accelerometer integrated, exactly
    EXPECT_EQ(est.fit_samples(), 0);               // the window is cleared once braking
  }
  {
    // Without the fit (the 1 Hz loop) and without the slip, 2 s of rolling leave the offset
    // and the speed visibly off: what the fit is for.
    EstimatorSpec loop = e;
    loop.roll_fit = 0.0;
    loop.roll_slip = 0.0;
    SpeedEstimatorState est(loop);
    double v_pedal = 0.0, b_ls = 0.0;
    run(loop, 0.0, est, v_pedal, b_ls);
    EXPECT_GT(std::abs(est.value() - (v0 + a * 3.0)), 0.015);  // at least the slip s v = 0.02 m/s
  }
  {
    // Noise of 0.05 m/s^2 rms at 1 kHz: the estimator's running sums give the two-pass line's
    // slope; its error is the noise's, about 0.05 sqrt(1.2 dt / T) = 1.4e-3 m/s^2 for T = 1.5 s.
    SpeedEstimatorState est(e);
    double v_pedal = 0.0, b_ls = 0.0;
    run(e, 0.05, est, v_pedal, b_ls);
    EXPECT_NEAR(est.bias(), b_ls, 1e-9);
    EXPECT_NEAR(est.bias(), b, 5.0 * 1.4e-3);
  }
  {
    // A roll shorter than the window: the loop's offset stands.
    EstimatorSpec longer = e;
    longer.roll_fit = 3.0;
    EstimatorSpec loop = longer;
    loop.roll_fit = 0.0;
    SpeedEstimatorState with_fit(longer), without(loop);
    double v1 = 0.0, v2 = 0.0, b1 = 0.0, b2 = 0.0;
    run(longer, 0.0, with_fit, v1, b1);
    run(loop, 0.0, without, v2, b2);
    EXPECT_EQ(with_fit.bias(), without.bias());
    EXPECT_EQ(with_fit.value(), without.value());
  }
}

}  // namespace
}  // namespace tl
