#include "tractionlab/controllers/bang_bang.hpp"

#include <algorithm>
#include <cmath>

#include "hand_back.hpp"
#include "low_speed_hold.hpp"

namespace tl::ctrl {
namespace {

double sign(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

}  // namespace

BangBang::BangBang(const BangBangParams& p) : p_(p) { reset(); }

void BangBang::reset() { st_ = BangBangState{}; }

WheelCommand BangBang::update(const WheelMeasurement& m, double dt) {
  WheelCommand out;
  out.drive_torque = m.drive_demand;
  const double cap = std::clamp(m.brake_demand, 0.0, p_.max_brake_torque);  // min(T_driver, T_max)
  const double vstar = std::max(m.v, m.wheel_speed);
  bool active = m.brake_demand > p_.min_demand && vstar >= p_.min_speed;
  if (p_.latch_hand_back &&
      handed_back_now(st_.handed_back, st_.active, m.brake_demand, p_.min_demand, vstar, p_.min_speed))
    active = false;
  st_.active = active;
  if (!active) {
    // Valves at rest: the driver's torque passes through and the state follows it.
    st_.valve = 0.0;
    st_.has_prev = false;
    st_.brake_mean = 0.0;
    st_.holding = false;
    st_.hold_dump = false;
    st_.torque = cap;
    out.brake_torque = cap;
    return out;
  }

  double s = (m.v - m.wheel_speed) / vstar;  // eq. (6), measured
  if (p_.speed_error) s += *p_.speed_error / vstar;  // the estimate's error band
  // The hold starts only with the wheel recovering (its reading rising) and under 2 s_ref, never
  // mid-dip in a cycle: on snow a wheel deep in slip gets less from the tire than the held brake.
  const bool rising = st_.has_prev && m.wheel_speed > st_.prev_wheel_speed;
  st_.prev_wheel_speed = m.wheel_speed;
  st_.has_prev = true;
  const double s_ref = p_.slip_ref;
  if (p_.hold_speed && hold_engaged(st_.holding, st_.brake_mean, vstar, *p_.hold_speed, rising && s < 2.0 * s_ref)) {
    // Low-speed hold (docs/brakes.md, "The baselines through real sensing"): below v_hold the
    // sensed slip is aliased by the ring; hold a fraction of the brake learned above it.
    st_.torque = std::min(held_brake(st_.brake_mean, st_.hold_dump, p_.hold_fraction, s, 2.0 * s_ref, s_ref), cap);
  } else {
    double cmd = sign(p_.slip_ref - s);               // relay: build below s_ref, release above
    if (p_.hold_band && std::abs(p_.slip_ref - s) <= *p_.hold_band) cmd = 0.0;  // hold inside the band
    double rate = p_.torque_rate;
    if (p_.rate_speed && vstar < *p_.rate_speed) rate *= (vstar / *p_.rate_speed) * (vstar / *p_.rate_speed);
    // Lag and torque advanced exactly over dt for the command held: c relaxes to cmd
    // with time constant tau, and T integrates R c (its exact integral over the step).
    const double a = 1.0 - std::exp(-dt / p_.hydraulic_lag);
    const double c0 = st_.valve;
    st_.valve = c0 + a * (cmd - c0);
    st_.torque += rate * (cmd * dt - (cmd - c0) * p_.hydraulic_lag * a);
    st_.torque = std::clamp(st_.torque, 0.0, cap);
    if (p_.hold_speed) hold_learn(st_.brake_mean, st_.torque, dt, p_.hold_window);
  }

  out.brake_torque = st_.torque;
  out.phase = Phase::Braking;
  out.slip_ref = p_.slip_ref;
  out.mu_est = 0.0;
  out.control = cap - st_.torque;
  return out;
}

}  // namespace tl::ctrl
