#include "tractionlab/sim/brake_actuator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace tl {
namespace {

// Events within this of a step's end act at the end (the clock is a sum of steps).
constexpr double kEps = 1e-9;  // s

double orifice_k(const HydraulicSpec& p, double diameter) {
  const double area = std::numbers::pi / 4.0 * diameter * diameter;
  return p.discharge_coefficient * area * std::sqrt(2.0 / p.fluid_density) / p.compliance;
}

}  // namespace

double orifice_approach(double p, double target, double k, double h) {
  const double d = target - p;
  const double u = std::sqrt(std::abs(d)) - 0.5 * k * h;
  if (u <= 0.0) return target;
  return target - std::copysign(u * u, d);
}

double orifice_time(double p0, double p1, double target, double k) {
  if (!(k > 0.0)) return std::numeric_limits<double>::infinity();
  return std::max(0.0, 2.0 * (std::sqrt(std::abs(target - p0)) - std::sqrt(std::abs(target - p1))) / k);
}

HydraulicWheel::HydraulicWheel(const HydraulicSpec& p, double gain, double dt)
    : p_(p), gain_(gain), k_in_(orifice_k(p, p.inlet_diameter)), k_out_(orifice_k(p, p.outlet_diameter)) {
  // At most two events a step (a state and a switch back inside the step) are pending
  // over the delay: no allocation while running.
  const double steps = dt > 0.0 ? std::ceil(p.valve_delay / dt) : 0.0;
  ev_.reserve(static_cast<std::size_t>(2.0 * std::min(steps, 1e6)) + 16);
}

void HydraulicWheel::push(double at, ValveState s) {
  if (head_ == ev_.size()) {
    ev_.clear();
    head_ = 0;
  } else if (ev_.size() == ev_.capacity() && head_ > 0) {
    ev_.erase(ev_.begin(), ev_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  ev_.push_back(Event{at, s});
}

void HydraulicWheel::command(ValveState s) {
  if (s == asked_) return;
  push(t_ + p_.valve_delay, s);
  asked_ = s;
}

void HydraulicWheel::piece(State& st, double ps, double h) const {
  if (!(h > 0.0)) return;
  const double c = p_.compliance, pa = p_.accumulator_pressure;
  double inflow = 0.0;  // m^3 into the accumulator
  switch (st.s) {
    case ValveState::Build: st.p = orifice_approach(st.p, ps, k_in_, h); break;
    case ValveState::Hold:
      if (st.p > ps) st.p = orifice_approach(st.p, ps, k_in_, h);  // the inlet's check valve
      break;
    case ValveState::Dump:
      if (st.p > pa) {
        const double p1 = orifice_approach(st.p, pa, k_out_, h);
        inflow = c * (st.p - p1);
        st.p = p1;
      }
      break;
  }
  st.va = std::max(0.0, st.va + inflow - p_.pump_flow * h);
  if (st.va > p_.accumulator_volume) {  // full: what it cannot take stays in the wheel cylinder
    st.p += (st.va - p_.accumulator_volume) / c;
    st.va = p_.accumulator_volume;
  }
  st.p = std::max(0.0, st.p);
}

std::size_t HydraulicWheel::run(State& st, double ps, double t0, double t1, std::size_t i) const {
  double t = t0;
  while (i < ev_.size() && ev_[i].at <= t1 + kEps) {
    const double at = std::clamp(ev_[i].at, t, t1);
    piece(st, ps, at - t);
    t = at;
    st.s = ev_[i].s;
    ++i;
  }
  piece(st, ps, t1 - t);
  return i;
}

double HydraulicWheel::predict(double p_source) const {
  State s = st_;
  run(s, p_source, t_, t_ + p_.valve_delay, head_);
  return s.p;
}

void HydraulicWheel::track(double p_req, double p_source, double dt) {
  const double p0 = predict(p_source);
  const double pa = p_.accumulator_pressure;
  if (p_req > p0 + p_.pressure_band && p_source > p0) {
    const double on = orifice_time(p0, std::min(p_req, p_source), p_source, k_in_);
    command(ValveState::Build);
    if (on < dt) {  // close the inlet inside the coming step, at the pressure asked
      push(t_ + p_.valve_delay + on, ValveState::Hold);
      asked_ = ValveState::Hold;
    }
  } else if (p_req < p0 - p_.pressure_band && p0 > pa) {
    const double on = orifice_time(p0, std::max(p_req, pa), pa, k_out_);
    command(ValveState::Dump);
    if (on < dt) {
      push(t_ + p_.valve_delay + on, ValveState::Hold);
      asked_ = ValveState::Hold;
    }
  } else {
    command(ValveState::Hold);
  }
}

void HydraulicWheel::step(double p_source, double dt) {
  const double t1 = t_ + dt;
  head_ = run(st_, p_source, t_, t1, head_);
  t_ = t1;
}

}  // namespace tl
