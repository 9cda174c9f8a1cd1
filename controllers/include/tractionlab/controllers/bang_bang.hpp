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

#include <optional>

#include "tractionlab/controllers/controller.hpp"

namespace tl::ctrl {

struct BangBangParams {
  double slip_ref = 0.2;             ///< s_ref, paper sign (positive braking), 1 (the Simulink example: 0.2)
  double hydraulic_lag = 0.01;       ///< tau, first-order lag time constant, s (> 0; the Simulink example: 0.01)
  double torque_rate = 10000.0;      ///< R, brake-torque rate at full valve command, N m/s (> 0)
  double max_brake_torque = 5000.0;  ///< T_max, N m
  double min_demand = 1.0;           ///< regulates only while the brake demand exceeds this, N m
  double min_speed = 1.0;            ///< and v* = max(v, r w) is at least this, m/s
  // Through a real signal chain (docs/brakes.md, "The baselines through real sensing");
  // unset by default, and then the law is exactly as above.
  /// Half-width h of a hold band, 1: c_cmd = +1 below s_ref - h, -1 above s_ref + h, 0 (hold)
  /// inside; unset: the two-level relay.
  std::optional<double> hold_band;
  /// Speed v_R below which R is scheduled as R (v* / v_R)^2, m/s: the slip's response to a
  /// torque grows as 1 / v and the ring's edge period as 1 / v; unset: R at every speed.
  std::optional<double> rate_speed;
  /// Once v* falls below min_speed during a brake application the law stays off until the
  /// demand is released (production ABS hands back for the rest of the stop: a stale wheel
  /// reading above min_speed would otherwise re-engage it); false: v* decides every tick.
  bool latch_hand_back = false;
  /// The reference speed's error band e, m/s: the slip is read as s + e / v* (an estimate e low
  /// under-reads the slip by about e / v, which grows at low speed); unset: s.
  std::optional<double> speed_error;
  /// Braking: the low-speed hold speed v_hold, m/s. Once the sensed v* is below it, on the first
  /// tick with the wheel recovering (the reading rising) and the sensed slip under 2 s_ref, the law
  /// stops modulating (the ring's edge period is then a large part of the wheel-tire mode's
  /// period and the slip it reads is aliased) and holds the brake at hold_fraction times the
  /// mean brake it applied over the last hold_window above it, latched until the law lets go
  /// (the demand released or v* < min_speed); still active. While holding, a sensed slip above
  /// 2 s_ref dumps (0 N m) until it is under s_ref and lowers the mean by hold_fraction (a held
  /// brake above what the tire gives). Unset: no hold (exactly as above).
  std::optional<double> hold_speed;
  double hold_fraction = 0.85;  ///< fraction of the learned mean brake that is held, 1 (with hold_speed)
  double hold_window = 0.5;     ///< time constant of the learned mean brake, s (with hold_speed): one limit cycle on snow
};

/// The scenario keys of this law (controller.type: bang_bang), for the loader, the
/// docs and validate(); V is a field visitor (src/scenario/fields.hpp). slip_ref,
/// min_speed and the torque limit are shared with the other laws and set by the scenario.
template <class V>
void describe(V& v, BangBangParams& p) {
  v.positive("hydraulic_lag", p.hydraulic_lag, "s", "tau: first-order lag of the valve command (the Simulink example: 0.01)");
  v.positive("torque_rate", p.torque_rate, "N m/s", "R: brake-torque rate at full valve command");
  v.open("hold_band", p.hold_band, 0.0, 1.0, "1", "h: hold (c_cmd = 0) while |s - s_ref| <= h; unset: a two-level relay");
  v.positive("rate_speed", p.rate_speed, "m/s", "v_R: below it R is scheduled as R (v* / v_R)^2; unset: R at every speed");
  v.flag("latch_hand_back", p.latch_hand_back, "below min_speed the law stays off until the brake demand is released");
  v.positive("speed_error", p.speed_error, "m/s", "the reference speed's error band e: the law reads the slip as s + e / v*; unset: s");
  v.positive("hold_speed", p.hold_speed, "m/s",
             "braking: below this v*, from a tick with the wheel recovering under 2 s_ref, hold the brake at "
             "hold_fraction of its mean over the last hold_window instead of modulating on the aliased sensed "
             "slip (a slip above 2 s_ref then dumps and steps the mean down); unset: no hold");
  v.open("hold_fraction", p.hold_fraction, 0.0, 1.0, "1", "fraction of the learned mean brake held below hold_speed");
  v.positive("hold_window", p.hold_window, "s", "time constant of the learned mean brake (with hold_speed)");
}

/// The evolving state, apart from the parameters.
struct BangBangState {
  double valve = 0.0;   ///< c, lagged valve command, 1, in [-1, 1] (+1 build, -1 release)
  double torque = 0.0;  ///< T, the brake torque the valve lets through, N m
  bool handed_back = false;  ///< latch_hand_back: fell below min_speed in this brake application
  double brake_mean = 0.0;  ///< hold_speed: mean brake applied above hold_speed, N m
  bool holding = false;     ///< hold_speed: below it, the brake is held
  bool hold_dump = false;   ///< hold_speed: holding, and dumping after a slip above 2 lambda (s_ref)
  double prev_wheel_speed = 0.0;  ///< hold_speed: r w of the last active tick, m/s
  bool has_prev = false;    ///< hold_speed: a previous active sample exists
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
