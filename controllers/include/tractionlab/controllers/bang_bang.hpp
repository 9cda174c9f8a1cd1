// Baseline ABS: slip-threshold bang-bang control with a hydraulic lag, after the
// classic MathWorks Simulink ABS example (sldemo_absbrake: a relay on the slip
// error, "hydraulic lag" 1/(T_B s + 1), an integrator to brake pressure). One
// instance per wheel.
//
// Per control tick, with the measured slip s = (v - r w) / max(v, r w) (eq. 6,
// positive braking):
//
//   c_cmd = sign(s_ref - s)                    build (+1) below the reference, release (-1) above
//   tau dc/dt = c_cmd - c                      hydraulic lag; exact step for c_cmd held:
//                                              c += (1 - exp(-dt / tau)) (c_cmd - c)
//   dT/dt = R c                                torque rate R (N m/s), integrated (forward Euler)
//   T in [0, min(T_driver, T_max)]             clamped each tick (the state itself: no wind-up);
//                                              an ABS valve cannot exceed the master cylinder
//
// Active (phase Braking) while the driver's brake demand exceeds min_demand and
// v* = max(v, r w) >= min_speed. While inactive the driver's torque passes through
// (clamped to [0, T_max]), T follows it and the lag state c returns to 0, so a
// regulation starts from the torque the wheel has, with the valve at rest: from
// the first braking tick the torque builds at R c, not as a step to the demand.
#pragma once

#include "tractionlab/controllers/controller.hpp"

namespace tl::ctrl {

struct BangBangParams {
  double slip_ref = 0.2;             ///< s_ref, paper sign (positive braking), 1 (the Simulink example: 0.2)
  double hydraulic_lag = 0.01;       ///< tau, first-order lag time constant, s (> 0; the Simulink example: 0.01)
  double torque_rate = 10000.0;      ///< R, brake-torque rate at full valve command, N m/s (> 0)
  double max_brake_torque = 5000.0;  ///< T_max, N m
  double min_demand = 1.0;           ///< regulates only while the brake demand exceeds this, N m
  double min_speed = 1.0;            ///< and v* = max(v, r w) is at least this, m/s
};

/// The scenario keys of this law (controller.type: bang_bang), for the loader, the
/// docs and validate(); V is a field visitor (src/scenario/fields.hpp). slip_ref,
/// min_speed and the torque limit are shared with the other laws and set by the scenario.
template <class V>
void describe(V& v, BangBangParams& p) {
  v.positive("hydraulic_lag", p.hydraulic_lag, "s", "tau: first-order lag of the valve command (the Simulink example: 0.01)");
  v.positive("torque_rate", p.torque_rate, "N m/s", "R: brake-torque rate at full valve command");
}

/// The evolving state, apart from the parameters.
struct BangBangState {
  double valve = 0.0;   ///< c, lagged valve command, 1, in [-1, 1] (+1 build, -1 release)
  double torque = 0.0;  ///< T, the brake torque the valve lets through, N m
  bool active = false;  ///< regulating on the last tick
};

class BangBang final : public WheelController {
 public:
  explicit BangBang(const BangBangParams& p);
  void reset() override;
  /// brake_torque = T; phase Braking while regulating; slip_ref = s_ref then (0 otherwise);
  /// mu_est = 0; control = min(T_driver, T_max) - T, the torque the ABS takes off the
  /// driver's demand (N m, >= 0). drive_torque passes the driver's demand.
  WheelCommand update(const WheelMeasurement& m, double dt) override;

  const BangBangState& state() const { return st_; }
  const BangBangParams& params() const { return p_; }

 private:
  BangBangParams p_;
  BangBangState st_;
};

}  // namespace tl::ctrl
