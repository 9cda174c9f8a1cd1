// The hydraulic brake modulator of one wheel (brakes.actuator: hydraulic;
// docs/brakes.md): a normally open inlet valve between the source (the master
// cylinder, or the return pump for TCS) and the wheel cylinder, a normally closed
// outlet valve from the wheel cylinder to a low-pressure accumulator, emptied by
// the return pump. Flow through an open valve follows the orifice law
//
//   Q = Cd A sqrt(2 |dp| / rho) sign(dp),
//
// the wheel cylinder (caliper, hose, fluid) is a linear compliance C = dV/dp, so
//
//   dp/dt = Q / C = k sign(dp) sqrt(|dp|),   k = Cd A sqrt(2 / rho) / C   (Pa^0.5/s)
//
// with the closed-form solution toward a constant pressure p_t
//
//   sqrt(|p_t - p(t)|) = sqrt(|p_t - p(0)|) - k t / 2,   reached at t* = 2 sqrt(|p_t - p(0)|) / k,
//
// which the step uses exactly (piecewise, with the valve switching times inside a
// step): no stiffness, the same result at any dt for constant sources. Valve states:
//   Build  inlet open,  outlet closed: p -> p_source (both ways: fluid returns to the
//          master cylinder when the driver lifts the pedal)
//   Hold   both closed: p stays (the inlet's check valve still returns fluid when
//          p > p_source, at the inlet's k)
//   Dump   inlet closed, outlet open: p -> p_accumulator, the volume C dp goes into the
//          accumulator; the pump empties it at pump_flow; a full accumulator limits the
//          dump to the pump's flow (the excess stays in the wheel cylinder).
// A commanded state takes effect valve_delay later (its switching time, exactly,
// also between steps). Torque = K p with the brake gain K, N m/Pa. Deterministic:
// no allocation after construction, no randomness.
#pragma once

#include <cstddef>
#include <vector>

#include "tractionlab/scenario/brakes_spec.hpp"

namespace tl {

/// The valve state in effect (CSV encoding: +1 build, 0 hold, -1 dump).
enum class ValveState { Build = 1, Hold = 0, Dump = -1 };

class HydraulicWheel {
 public:
  /// gain: brake gain K, N m/Pa (>= 0). dt: the physics step, s (sizes the event queue).
  HydraulicWheel(const HydraulicSpec& p, double gain, double dt);

  /// Ask for valve state s now; it acts valve_delay later. Repeating the state asked
  /// last does nothing.
  void command(ValveState s);
  /// The inner pressure loop, once a physics step, before step(): chooses the valve
  /// states (and a switch inside the coming step) so that the pressure reaches
  /// p_req (Pa) valve_delay from now, from the model's own prediction of the
  /// pressure then (production ABS estimates the wheel pressure from the valve
  /// timing in the same way). |p_req - p| < pressure_band holds.
  void track(double p_req, double p_source, double dt);
  /// Integrate over dt (s) with the inlet's source pressure p_source (Pa), constant
  /// over the step.
  void step(double p_source, double dt);

  double pressure() const { return st_.p; }           ///< wheel-cylinder pressure, Pa, >= 0
  double torque() const { return gain_ * st_.p; }     ///< brake torque K p, N m, >= 0
  double gain() const { return gain_; }               ///< K, N m/Pa
  ValveState valve() const { return st_.s; }          ///< the state in effect now
  double accumulator_volume() const { return st_.va; }  ///< fluid in the accumulator, m^3
  double time() const { return t_; }                  ///< the modulator's clock, s
  /// k of the inlet and the outlet orifice into C, Pa^0.5/s.
  double k_inlet() const { return k_in_; }
  double k_outlet() const { return k_out_; }
  /// Pressure valve_delay from now, with the commands already given, the source held.
  double predict(double p_source) const;

 private:
  struct State {
    double p = 0.0;   // Pa
    double va = 0.0;  // m^3
    ValveState s = ValveState::Build;  // at rest: inlet open, outlet closed
  };
  struct Event {
    double at;  // s, on the modulator's clock
    ValveState s;
  };
  void piece(State& st, double ps, double h) const;
  std::size_t run(State& st, double ps, double t0, double t1, std::size_t i) const;
  void push(double at, ValveState s);

  HydraulicSpec p_;
  double gain_;
  double k_in_, k_out_;
  State st_;
  ValveState asked_ = ValveState::Build;
  double t_ = 0.0;
  std::vector<Event> ev_;  // pending, ordered by time; ev_[head_..] not yet in effect
  std::size_t head_ = 0;
};

/// sqrt(|target - p|) falls at k/2 per second until p reaches target (exact solution of
/// dp/dt = k sign(target - p) sqrt(|target - p|) over h seconds).
double orifice_approach(double p, double target, double k, double h);
/// Time to go from p0 to p1 toward target (p1 between p0 and target), s.
double orifice_time(double p0, double p1, double target, double k);

}  // namespace tl
