#include "tractionlab/controllers/rule_based.hpp"

#include <algorithm>
#include <cmath>

#include "hand_back.hpp"
#include "low_speed_hold.hpp"

namespace tl::ctrl {

RuleBasedAbs::RuleBasedAbs(const RuleBasedAbsParams& p) : p_(p) { reset(); }

void RuleBasedAbs::reset() { st_ = RuleBasedAbsState{}; }

void RuleBasedAbs::enter(AbsCyclePhase ph) {
  if (ph == AbsCyclePhase::Release && st_.phase != AbsCyclePhase::Release) ++st_.cycles;
  if (ph != st_.phase) st_.time_in_phase = 0.0;
  st_.phase = ph;
}

void RuleBasedAbs::regulating(WheelCommand& out, double cap) const {
  // A regulating tick's outputs, the same in torque and in valve mode: the torque the
  // law holds (valve mode: K p as measured) and its reduction from the driver's cap.
  out.brake_torque = st_.torque;
  out.phase = Phase::Braking;
  out.slip_ref = p_.slip_threshold;
  out.mu_est = 0.0;
  out.control = cap - st_.torque;
}

WheelCommand RuleBasedAbs::update(const WheelMeasurement& m, double dt) {
  // The wheel acceleration from successive samples, kept up to date while inactive
  // so that it is valid on the first regulating tick.
  if (p_.tooth_length) {
    st_.since_change += dt;
    if (!st_.has_prev) {
      st_.edge_speed = m.wheel_speed;
      st_.since_change = 0.0;
    } else if (m.wheel_speed != st_.edge_speed) {
      // A new reading of a period-timed ring: the mean speed over the last tooth interval,
      // exact at its middle; the last one's middle lies (P_k + P_{k-1}) / 2 earlier, P = travel / w.
      // A change sooner than half the new period is no edge (the ring's missing-edge bound
      // lowering the reading, or a dropout): then over the time since the last change.
      const double w0 = st_.edge_speed, w1 = m.wheel_speed, L = *p_.tooth_length;
      const bool edge = w0 > 0.0 && w1 > 0.0 && st_.since_change >= 0.5 * L / w1;
      const double span = edge ? 0.5 * (L / w1 + L / w0) : st_.since_change;
      st_.edge_accel = span > 0.0 ? (w1 - w0) / span : 0.0;
      st_.edge_speed = w1;
      st_.since_change = 0.0;
    }
  }
  if (st_.has_prev && dt > 0.0) {
    const double raw = p_.tooth_length ? st_.edge_accel : (m.wheel_speed - st_.prev_wheel_speed) / dt;
    const double k = p_.accel_filter_time > 0.0 ? 1.0 - std::exp(-dt / p_.accel_filter_time) : 1.0;
    st_.wheel_accel += k * (raw - st_.wheel_accel);
  }
  const bool rising = st_.has_prev && m.wheel_speed > st_.prev_wheel_speed;  // the reading rises: the wheel recovers
  st_.prev_wheel_speed = m.wheel_speed;
  st_.has_prev = true;

  WheelCommand out;
  out.drive_torque = m.drive_demand;
  const double cap = std::clamp(m.brake_demand, 0.0, p_.max_brake_torque);  // min(T_driver, T_max)
  const double vstar = std::max(m.v, m.wheel_speed);
  bool active = m.brake_demand > p_.min_demand && vstar >= p_.min_speed;
  if (p_.latch_hand_back &&
      handed_back_now(st_.handed_back, st_.active, m.brake_demand, p_.min_demand, vstar, p_.min_speed))
    active = false;
  if (!active) {
    // Valves at rest: the driver's torque passes through; the next regulation starts at phase 1.
    st_.active = false;
    st_.phase = AbsCyclePhase::Build;
    st_.time_in_phase = 0.0;
    st_.cycles = 0;
    st_.brake_mean = 0.0;
    st_.holding = false;
    st_.hold_dump = false;
    st_.torque = cap;
    out.brake_torque = cap;
    return out;
  }
  st_.active = true;

  const double aw = st_.wheel_accel;
  double s = (m.v - m.wheel_speed) / vstar;  // eq. (6), measured
  if (p_.speed_error) s += *p_.speed_error / vstar;  // the estimate's error band
  // The hold starts only with the wheel recovering (its reading rising) and under 2 lambda, never
  // mid-dip in a cycle: on snow a wheel deep in slip gets less from the tire than the held brake.
  if (p_.hold_speed &&
      hold_engaged(st_.holding, st_.brake_mean, vstar, *p_.hold_speed, rising && s < 2.0 * p_.slip_threshold)) {
    // Low-speed hold (docs/brakes.md, "The baselines through real sensing"): below v_hold the
    // sensed slip and a_w are aliased by the ring; hold a fraction of the brake learned above it
    // (valves: as a torque request, which the modulator's inner pressure loop holds).
    const double lambda = p_.slip_threshold;
    st_.torque = std::min(held_brake(st_.brake_mean, st_.hold_dump, p_.hold_fraction, s, 2.0 * lambda, lambda), cap);
    regulating(out, cap);
    return out;
  }

  const bool decel = aw < -p_.decel_threshold;      // the -a signal
  const bool accel = aw > p_.accel_threshold;       // the +a signal
  const bool accel_high = aw > p_.accel_threshold_high;  // the +A signal
  const bool slipping = s > p_.slip_threshold;
  const bool deep = p_.release_slip && s > *p_.release_slip;  // release at once, and keep releasing
  const double t = st_.time_in_phase + 1e-12;  // time already spent in the phase (rounding-proof)

  using P = AbsCyclePhase;
  const P before = st_.phase;
  switch (st_.phase) {
    case P::Build:  // 1
      if (slipping) enter(P::Release);
      else if (decel) enter(P::HoldDecel);
      break;
    case P::HoldDecel:  // 2
      if (slipping) enter(P::Release);
      else if (!decel) enter(P::SlowBuild);
      break;
    case P::Release:  // 3 (8)
      if (!decel && !deep && t >= p_.min_release_time) enter(P::HoldLow);
      break;
    case P::HoldLow:  // 4
      if (accel_high) enter(P::BuildAccel);
      else if (accel) enter(P::HoldHigh);
      else if (decel) enter(P::Release);
      else if (t >= p_.hold_time) enter(slipping ? P::Release : P::SlowBuild);  // low mu: release in steps; else stable
      break;
    case P::BuildAccel:  // 5
      if (!accel_high) enter(P::HoldHigh);
      break;
    case P::HoldHigh:  // 6
      if (accel_high) enter(P::BuildAccel);
      else if (!accel) enter(P::SlowBuild);
      break;
    case P::SlowBuild:  // 7
      if (decel || slipping) enter(P::Release);  // 8
      break;
  }
  if (deep && st_.phase != P::Release) enter(P::Release);

  if (p_.valves) {
    // Native valve states (a hydraulic modulator): the phases are what the valves do;
    // phase 7's stepped build is a train of build pulses and holds.
    if (st_.phase == P::Release && before != P::Release) st_.release_pressure = m.brake_pressure;
    Valve valve = Valve::Hold;
    // build_limit: after a release, the fast build stops short of the pressure that released it.
    const bool limited = p_.build_limit && st_.cycles > 0 && m.brake_pressure >= *p_.build_limit * st_.release_pressure;
    switch (st_.phase) {
      case P::Build:
      case P::BuildAccel:
        if (limited) {
          const double tau = std::fmod(st_.time_in_phase + 1e-9, p_.pulse_build_time + p_.pulse_hold_time);
          valve = tau < p_.pulse_build_time ? Valve::Build : Valve::Hold;
        } else {
          valve = Valve::Build;
        }
        break;
      case P::Release: valve = Valve::Dump; break;
      case P::HoldDecel:
      case P::HoldLow:
      case P::HoldHigh: valve = Valve::Hold; break;
      case P::SlowBuild: {
        const double tau = std::fmod(st_.time_in_phase + 1e-9, p_.pulse_build_time + p_.pulse_hold_time);
        valve = tau < p_.pulse_build_time ? Valve::Build : Valve::Hold;
        break;
      }
    }
    st_.time_in_phase += dt;
    st_.torque = p_.brake_gain * m.brake_pressure;  // what the wheel cylinder applies
    if (p_.hold_speed) hold_learn(st_.brake_mean, st_.torque, dt, p_.hold_window);
    out.valve = valve;
    regulating(out, cap);
    return out;
  }

  double rate = 0.0;  // N m/s
  switch (st_.phase) {
    case P::Build:
    case P::BuildAccel: rate = p_.build_rate; break;
    case P::SlowBuild: rate = p_.slow_build_rate; break;
    case P::Release: rate = -p_.release_rate; break;
    case P::HoldDecel:
    case P::HoldLow:
    case P::HoldHigh: rate = 0.0; break;
  }
  st_.torque = std::clamp(st_.torque + rate * dt, 0.0, cap);
  if (p_.hold_speed) hold_learn(st_.brake_mean, st_.torque, dt, p_.hold_window);
  st_.time_in_phase += dt;
  regulating(out, cap);
  return out;
}

}  // namespace tl::ctrl
