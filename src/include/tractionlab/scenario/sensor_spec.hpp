// The `sensors:` section: what the ECU senses (toothed-ring wheel-speed sensors,
// the body's inertial sensors) and how it estimates the vehicle's reference speed.
// Absent: ideal sensing (every controller reads the plant's true v and r w, as
// before). Models and equations: docs/sensors.md. Part of scenario.hpp.
#pragma once

#include "tractionlab/scenario/choices.hpp"

namespace tl {

/// How the ECU turns a toothed ring's pulses into a wheel speed.
enum class WheelSensing { Period, Count };
/// The vehicle reference-speed estimator.
enum class SpeedEstimator { SelectHigh, Fusion };

inline constexpr Named<WheelSensing> kWheelSensings[] = {
    {"period", WheelSensing::Period, "time between tooth edges (on the ECU's timer): a new value at every edge"},
    {"count", WheelSensing::Count, "edges counted in a fixed window: a new value at the end of every window"}};
inline constexpr Named<SpeedEstimator> kSpeedEstimators[] = {
    {"select_high", SpeedEstimator::SelectHigh,
     "the fastest sensed wheel (the slowest in traction), its rate of change held to [-decel_limit, accel_limit]"},
    {"fusion", SpeedEstimator::Fusion,
     "the accelerometer integrated, corrected by the wheel speeds: both ways while rolling freely, only upwards "
     "(a wheel faster than the estimate) while braking"}};

/// One inertial channel (accelerometer axis or yaw-rate gyro).
struct InertialChannelSpec {
  double noise = 0.0;  ///< white noise on each ECU reading, rms (m/s^2 or rad/s)
  double bias = 0.0;   ///< constant offset (m/s^2 or rad/s)
  double delay = 0.0;  ///< transport delay, s (a whole number of physics steps)
};

template <class V>
void describe(V& v, InertialChannelSpec& c, const char* unit) {
  v.nonneg("noise", c.noise, unit, "white noise on each reading (at the control rate), rms");
  v.number("bias", c.bias, unit, "constant offset of the reading");
  v.nonneg("delay", c.delay, "s", "transport delay (a whole number of physics steps)");
}

struct WheelSensorSpec {
  int teeth = 48;                              ///< teeth on the ring, 1
  WheelSensing method = WheelSensing::Period;  ///< period | count
  double window = 0.005;        ///< count: the counting window, s (a whole number of physics steps)
  double timer = 1e-6;          ///< period: the resolution of the ECU's edge timer, s (0: exact edge times)
  double noise = 0.0;           ///< white noise on each new reading, m/s rms
  double delay = 0.0;           ///< transport delay, s (a whole number of physics steps)
  double min_speed = 0.8;       ///< below it the sensor gives no signal: the reading is 0, m/s
  double radius_error = 0.0;    ///< the ECU's radius is r (1 + radius_error): a worn or under-inflated tire, 1
  double filter = 0.0;          ///< time constant of the ECU's first-order low-pass on the reading, s (0: none)
};

template <class V>
void describe(V& v, WheelSensorSpec& w) {
  v.whole("teeth", w.teeth, 1, 1000, "teeth", true, "1", "teeth on the ring (a pulse every 2 pi r / teeth of travel)");
  v.choice("method", w.method, kWheelSensings, "how the pulses become a speed");
  v.positive("window", w.window, "s", "count: the counting window (a whole number of physics steps)");
  v.nonneg("timer", w.timer, "s", "period: resolution of the ECU's edge timer (0: exact edge times)");
  v.nonneg("noise", w.noise, "m/s", "white noise on each new reading, rms");
  v.nonneg("delay", w.delay, "s", "transport delay (a whole number of physics steps)");
  v.nonneg("min_speed", w.min_speed, "m/s", "dropout: below it the reading is 0 (no signal)");
  v.open("radius_error", w.radius_error, -0.5, 0.5, "1", "the ECU's tire radius is r (1 + radius_error)");
  v.nonneg("filter", w.filter, "s", "time constant of the ECU's first-order low-pass on the reading (0: none)");
}

struct EstimatorSpec {
  SpeedEstimator type = SpeedEstimator::Fusion;  ///< select_high | fusion
  double decel_limit = 13.0;  ///< select_high: fastest fall of the estimate, m/s^2 (above the best tire's mu g)
  double accel_limit = 5.0;   ///< select_high: fastest rise of the estimate, m/s^2
  double rise_limit = 0.1;    ///< fusion: fastest rise of the estimate while braking, m/s^2
  double bandwidth = 1.0;     ///< fusion: corner frequency of the wheel-speed correction while no law regulates, Hz
  double catch_up = 0.02;     ///< fusion: time constant of the upward correction while braking, s
  double pitch_gradient = 0.0;  ///< fusion: the body's pitch per unit deceleration, rad per m/s^2 (nose down in braking)
  double confirm = 0.02;        ///< fusion: how long a wheel must read above the estimate before it raises it, s
  double stable_band = 0.005;   ///< fusion: a wheel rolls in stable slip while its w / v_ref stays within this of its 0.1 s mean, 1
  double anchor_time = 0.3;     ///< fusion: how long a wheel must be stable before the estimate anchors to it, s
  double anchor_slip = 0.05;    ///< fusion: anchor only to a wheel whose slip is below this, 1
  double anchor_bandwidth = 0.5;  ///< fusion: corner frequency of the anchor's correction (speed and accelerometer offset), Hz
  double pitch_frequency = 0.0;   ///< fusion: the body's pitch natural frequency, Hz (0: the pitch follows the deceleration at once)
  double pitch_damping = 0.0;     ///< fusion: the body's pitch damping ratio, 1 (with pitch_frequency)
  double confirm_travel = 0.0;    ///< fusion: the confirmation lasts at least this travel at the estimated speed, m (0: confirm alone)
  double coast_rolling = 0.0;     ///< fusion: the part of the coasting deceleration that does not pitch the body, constant term, m/s^2
  double coast_drag = 0.0;        ///< fusion: the same, per speed squared (drag at the centre of mass), 1/m
  double roll_slip = 0.0;   ///< fusion: the tires' slip rolling freely (rolling resistance on the slip stiffness), 1
  double roll_fit = 0.0;    ///< fusion: window of the least-squares fit of the offset while rolling freely, s (0: the loop's)
  double pitch_spring_share = 0.0;  ///< fusion, pitch model: the springs' share k / k_spring of a corner's vertical compliance, 1 (0: no suspension-line term)
  double pitch_load_balance = 0.0;  ///< fusion, pitch model: (b - a) / (2 h), the static front-rear load difference's lever, 1
  bool pitch_tilt = false;          ///< fusion, pitch model: the accelerometer's axis tilts with the pitch: a = (f_x + g sin theta) / cos theta
};

template <class V>
void describe(V& v, EstimatorSpec& e) {
  v.choice("type", e.type, kSpeedEstimators, "the reference-speed estimator");
  v.positive("decel_limit", e.decel_limit, "m/s^2", "select_high: fastest fall of the estimate");
  v.positive("accel_limit", e.accel_limit, "m/s^2", "select_high: fastest rise of the estimate");
  v.nonneg("rise_limit", e.rise_limit, "m/s^2", "fusion: fastest rise of the estimate while braking (a braked car does not speed up)");
  v.positive("bandwidth", e.bandwidth, "Hz", "fusion: corner frequency of the wheel-speed correction (both ways) while no law regulates");
  v.positive("catch_up", e.catch_up, "s", "fusion: time constant of the upward correction while braking");
  v.closed("pitch_gradient", e.pitch_gradient, 0.0, 0.1, "rad/(m/s^2)", "fusion: the body's pitch per m/s^2 of deceleration, the accelerometer read as a_x = f_x / (1 + g pitch_gradient)");
  v.nonneg("confirm", e.confirm, "s", "fusion: how long a wheel must read above the estimate while braking before it raises it (0: at once)");
  v.positive("stable_band", e.stable_band, "1", "fusion: a wheel is in stable slip while its w / v_ref stays within this of its 0.1 s mean");
  v.nonneg("anchor_time", e.anchor_time, "s", "fusion: how long a wheel must be in stable slip before the estimate anchors to it (steady braking, no law regulating)");
  v.closed("anchor_slip", e.anchor_slip, 0.0, 0.5, "1", "fusion: anchor only to a wheel whose slip is below this (0: never anchor)");
  v.positive("anchor_bandwidth", e.anchor_bandwidth, "Hz", "fusion: corner frequency of the anchor's correction of the speed and the accelerometer's offset");
  v.nonneg("pitch_frequency", e.pitch_frequency, "Hz", "fusion: the body's pitch natural frequency; the pitch the accelerometer sees lags the deceleration through this second-order model (0: it follows at once)");
  v.nonneg("pitch_damping", e.pitch_damping, "1", "fusion: the body's pitch damping ratio (with pitch_frequency)");
  v.nonneg("confirm_travel", e.confirm_travel, "m", "fusion: a wheel must read above the estimate for at least this travel (confirm_travel / v_ref) as well as for confirm: a released tire's overshoot relaxes over a few relaxation lengths, not a fixed time (0: confirm alone)");
  v.nonneg("coast_rolling", e.coast_rolling, "m/s^2", "fusion: the part of the coasting deceleration that does not pitch the body (the rolling resistance's share r / h, at the axle); the pitch model is driven by a + coast_rolling + coast_drag v_ref^2");
  v.nonneg("coast_drag", e.coast_drag, "1/m", "fusion: the same per speed squared (the drag c_air / m at the centre of mass, the rolling resistance's c2 g r / h)");
  v.closed("roll_slip", e.roll_slip, 0.0, 0.05, "1", "fusion: the fastest wheel's slip rolling freely (the rolling resistance on the tire's slip stiffness); while rolling the estimate follows w / (1 - roll_slip)");
  v.nonneg("roll_fit", e.roll_fit, "s", "fusion: the accelerometer's offset and the speed at the pedal from a least-squares line through the last roll_fit seconds of rolling freely (wheels minus the integrated accelerometer), not the loop's running value (0: the loop's)");
  v.closed("pitch_spring_share", e.pitch_spring_share, 0.0, 1.0, "1", "fusion, with pitch_frequency: the springs' share k / k_spring of a corner's vertical compliance; the suspension line pitches with the body and takes the brake force's component H theta, which stiffens the pitch by pitch_gradient pitch_spring_share A (A / g + pitch_load_balance) (0: left out)");
  v.closed("pitch_load_balance", e.pitch_load_balance, -1.0, 1.0, "1", "fusion, with pitch_spring_share: (b - a) / (2 h), the CG's distances to the front and rear axles and its height");
  v.flag("pitch_tilt", e.pitch_tilt, "fusion, with pitch_frequency: the accelerometer's axis pitches with the body, a = (f_x + g sin theta) / cos theta (off: a = f_x + g theta)");
}

struct SensorSpec {
  bool enabled = false;  ///< a `sensors:` section was given
  int seed = 1;          ///< seed of every random source (streams per wheel and channel derived from it)
  bool mirror = false;   ///< draw the mirror image's streams: left and right wheels swap, lateral and yaw noise change sign
  WheelSensorSpec wheel{};
  InertialChannelSpec accel{};     ///< longitudinal accelerometer, m/s^2
  InertialChannelSpec lateral{};   ///< car: lateral accelerometer, m/s^2
  InertialChannelSpec yaw_rate{};  ///< car: yaw-rate gyro, rad/s
  EstimatorSpec estimator{};
};

template <class V>
void describe(V& v, SensorSpec& s) {
  v.whole("seed", s.seed, 0, 2147483647, "seeds", false, "1", "seed of every random source (per-wheel streams derived from it)");
  v.flag("mirror", s.mirror, "the mirror image's random streams (left and right wheels swapped, lateral and yaw noise negated)");
  v.section("wheel", "toothed-ring wheel-speed sensors (every wheel)", [&] { describe(v, s.wheel); });
  v.section("accel", "longitudinal accelerometer on the body (sees g sin of pitch and grade)", [&] { describe(v, s.accel, "m/s^2"); });
  v.model_only(kCar, " (the quarter car has no lateral or yaw motion)", [&] {
    v.section("lateral", "lateral accelerometer on the body (sees g sin of roll)", [&] { describe(v, s.lateral, "m/s^2"); });
    v.section("yaw_rate", "yaw-rate gyro on the body", [&] { describe(v, s.yaw_rate, "rad/s"); });
  });
  v.section("estimator", "the vehicle reference-speed estimator", [&] { describe(v, s.estimator); });
}

}  // namespace tl
