// Baseline ABS: the classic rule-based control cycle on wheel-acceleration
// thresholds (Bosch; described in the Bosch Automotive Handbook and by Burton et
// al., "Anti-lock braking systems", and the ABS literature since). One instance per wheel.
//
// Signals, each control tick:
//   a_w = (r w_k - r w_{k-1}) / dt      circumferential wheel acceleration, m/s^2, from
//                                       successive wheel_speed samples (0 on the first tick),
//                                       optionally low-passed (accel_filter_time)
//   s   = (v - r w) / max(v, r w)       slip, eq. (6), positive braking
// Thresholds: -a (decel_threshold, the release trigger), +a (accel_threshold),
// +A (accel_threshold_high, +A > +a), and the slip switching threshold lambda.
//
// The cycle (phase numbers as in the Bosch description of a cycle on high friction):
//
//   1 Build       build at build_rate (the driver's pressure through the inlet valve);
//                 a_w < -a  -> 2 HoldDecel        (s > lambda -> 3 Release directly)
//   2 HoldDecel   hold: at -a the wheel may still be on the stable side of its mu-slip curve;
//                 s > lambda -> 3 Release;   a_w >= -a (it recovered) -> 7 SlowBuild
//   3 Release     release at release_rate, for at least min_release_time, until the
//                 deceleration is gone: a_w > -a -> 4 HoldLow
//   4 HoldLow     hold while the wheel re-accelerates:
//                 a_w > +A -> 5 BuildAccel;   a_w > +a -> 6 HoldHigh;
//                 a_w < -a -> 3 Release (still decelerating: not released enough);
//                 after hold_time without +a: s > lambda -> 3 Release (low friction: the
//                 wheel does not recover, so the pressure is released in further steps),
//                 else -> 7 SlowBuild (the wheel is stable again but never reached +a: without
//                 this exit it would hold a low torque for the rest of the stop)
//   5 BuildAccel  build at build_rate while a_w > +A (the wheel would overshoot into the
//                 stable range too far): a_w <= +A -> 6 HoldHigh
//   6 HoldHigh    hold while a_w > +a;   a_w > +A -> 5 BuildAccel;   a_w <= +a -> 7 SlowBuild
//   7 SlowBuild   build at slow_build_rate (the stepped, pulsed build of the real valve,
//                 here its mean rate) until the next instability:
//                 a_w < -a or s > lambda -> 3 Release (phase 8: later cycles release at -a
//                 without the hold of phase 2)
//
// The torque stays in [0, min(T_driver, T_max)]: the valves can only lower the driver's
// master-cylinder pressure. Active (phase Braking) while the brake demand exceeds
// min_demand and v* = max(v, r w) >= min_speed; while inactive the driver's torque
// passes through (clamped to [0, T_max]), the torque state follows it and the cycle
// returns to 1 Build, so each regulation starts from the wheel's torque.
//
// Transitions are evaluated first, and the tick then acts in the new phase (a
// release starts on the tick its trigger is seen). The literature gives the
// structure of the cycle; the values are tuned per vehicle. The defaults were tuned
// on the paper's wheel (I = 1.3 kg m^2, r = 0.3 m, 400 kg, from 20 m/s, the closed
// loop of tests/controllers/baselines_test.cpp): -a = 30 m/s^2, about 3 g, far beyond
// any road's deceleration and beyond the wheel's own response to the build rates (at
// 15 m/s^2 the slow build itself tripped -a at small slip, and on mu 0.2 the stop
// took twice the ideal distance v0^2 / (2 mu g); at 30 m/s^2 it takes 1.05-1.07
// times it on mu 0.2 to 1.0, slip peaking near 0.16).
#pragma once

#include <optional>

#include "tractionlab/controllers/controller.hpp"

namespace tl::ctrl {

struct RuleBasedAbsParams {
  double decel_threshold = 30.0;        ///< a of -a, m/s^2 (> 0): a_w < -a triggers hold (first cycle) or release
  double accel_threshold = 5.0;         ///< +a, m/s^2 (> 0)
  double accel_threshold_high = 40.0;   ///< +A, m/s^2 (> +a)
  double slip_threshold = 0.15;         ///< lambda, paper sign (positive braking), 1
  double build_rate = 20000.0;          ///< brake-torque build rate, phases 1 and 5, N m/s
  double slow_build_rate = 4000.0;      ///< brake-torque build rate, phase 7, N m/s
  double release_rate = 30000.0;        ///< brake-torque release rate, phase 3, N m/s
  double min_release_time = 0.005;      ///< a release lasts at least this, s
  double hold_time = 0.02;              ///< phase 4: after this without +a and with s > lambda, release again, s
  double accel_filter_time = 0.0;       ///< first-order filter on a_w, time constant, s; 0: none
  double max_brake_torque = 5000.0;     ///< T_max, N m
  double min_demand = 1.0;              ///< regulates only while the brake demand exceeds this, N m
  double min_speed = 1.0;               ///< and v* = max(v, r w) is at least this, m/s
  // Native valve states (brakes.actuator: hydraulic; docs/brakes.md): the phases set the
  // valves (1, 5 build; 2, 4, 6 hold; 3 dump; 7 build pulses and holds), the rates above unused.
  bool valves = false;                  ///< command valve states (set from brakes.actuator)
  double brake_gain = 0.0;              ///< K of this wheel, N m/Pa, for the reported torque K p (set from the brakes)
  double pulse_build_time = 0.001;      ///< valves: phase 7 build pulse, s
  double pulse_hold_time = 0.005;       ///< valves: phase 7 hold between pulses, s
  // Through a real signal chain (docs/brakes.md, "The baselines through real sensing"); each
  // unset by default, and then the law is exactly as above.
  /// Wheel travel per sensor edge, 2 pi r / teeth, m: a_w is the derivative over the ring's
  /// edge period, (w_k - w_{k-1}) / ((P_k + P_{k-1}) / 2) with P = travel / w, taken when the
  /// (period-timed, unfiltered) reading changes and held between changes; unset: per tick.
  std::optional<double> tooth_length;
  /// A sensed slip above this releases at once from any phase, and a release lasts while it
  /// stays above, 1 (> lambda); unset: only the cycle's rules.
  std::optional<double> release_slip;
  /// After the first release of a regulation, phases 1 and 5 build at full rate only below
  /// this fraction of the wheel-cylinder pressure at which the last release began, then in
  /// phase 7's pulses (valves only), 1; unset: full rate while the phase lasts.
  std::optional<double> build_limit;
  /// Once v* falls below min_speed during a brake application the law stays off until the
  /// demand is released (production ABS hands back for the rest of the stop: a stale wheel
  /// reading above min_speed would otherwise re-engage it); false: v* decides every tick.
  bool latch_hand_back = false;
  /// The reference speed's error band e, m/s: the slip is read as s + e / v* (an estimate e low
  /// under-reads the slip by about e / v, which grows at low speed); unset: s.
  std::optional<double> speed_error;
  /// Braking: the low-speed hold speed v_hold, m/s. Once the sensed v* is below it, on the first
  /// tick with the wheel recovering (the reading rising) and the sensed slip under 2 lambda, the law
  /// stops modulating (the ring's edge period is then a large part of the wheel-tire mode's
  /// period and the slip it reads is aliased) and holds the brake at hold_fraction times the
  /// mean brake it applied over the last hold_window above it, latched until the law lets go
  /// (the demand released or v* < min_speed); still active. While holding, a sensed slip above
  /// 2 lambda dumps (0 N m) until it is under lambda and lowers the mean by hold_fraction (a held
  /// brake above what the tire gives). Unset: no hold (exactly as above).
  std::optional<double> hold_speed;
  double hold_fraction = 0.85;  ///< fraction of the learned mean brake that is held, 1 (with hold_speed)
  double hold_window = 0.5;     ///< time constant of the learned mean brake, s (with hold_speed): one limit cycle on snow
};

/// The scenario keys of this law (controller.type: rule_based); see bang_bang.hpp.
template <class V>
void describe(V& v, RuleBasedAbsParams& p) {
  v.positive("decel_threshold", p.decel_threshold, "m/s^2", "-a: wheel deceleration r dw/dt below -a holds (first cycle) or releases");
  v.positive("accel_threshold", p.accel_threshold, "m/s^2", "+a: wheel acceleration that ends a release");
  v.positive("accel_threshold_high", p.accel_threshold_high, "m/s^2", "+A (> +a): wheel acceleration that rebuilds at once");
  v.positive("build_rate", p.build_rate, "N m/s", "brake-torque build rate, phases 1 and 5");
  v.positive("slow_build_rate", p.slow_build_rate, "N m/s", "brake-torque build rate, phase 7");
  v.positive("release_rate", p.release_rate, "N m/s", "brake-torque release rate, phase 3");
  v.positive("pulse_build_time", p.pulse_build_time, "s", "brakes.actuator hydraulic: phase 7 build pulse of the inlet valve");
  v.positive("pulse_hold_time", p.pulse_hold_time, "s", "brakes.actuator hydraulic: phase 7 hold between build pulses");
  v.positive("tooth_length", p.tooth_length, "m",
             "wheel travel per sensor edge (2 pi r / teeth): a_w over the ring's edge period, at each change of the reading; unset: per tick");
  v.open("release_slip", p.release_slip, 0.0, 1.0, "1",
             "a sensed slip above it releases at once, and a release lasts while it stays above; unset: none");
  v.open("build_limit", p.build_limit, 0.0, 1.0, "1",
             "hydraulic: phases 1 and 5 build fast only below this fraction of the pressure of the last release; unset: none");
  v.flag("latch_hand_back", p.latch_hand_back, "below min_speed the law stays off until the brake demand is released");
  v.positive("speed_error", p.speed_error, "m/s", "the reference speed's error band e: the law reads the slip as s + e / v*; unset: s");
  v.positive("hold_speed", p.hold_speed, "m/s",
             "braking: below this v*, from a tick with the wheel recovering under 2 lambda, hold the brake at "
             "hold_fraction of its mean over the last hold_window instead of modulating on the aliased sensed "
             "slip (a slip above 2 lambda then dumps and steps the mean down); unset: no hold");
  v.open("hold_fraction", p.hold_fraction, 0.0, 1.0, "1", "fraction of the learned mean brake held below hold_speed");
  v.positive("hold_window", p.hold_window, "s", "time constant of the learned mean brake (with hold_speed)");
  // A cross-field rule: blames the first of its keys the section gives (at that key).
  v.rule({"accel_threshold_high", "accel_threshold"}, true, [&] { return p.accel_threshold_high > p.accel_threshold; },
         "'{P}.accel_threshold_high' (+A) must exceed accel_threshold (+a)");
}

/// The phases of the cycle (numbers as above).
enum class AbsCyclePhase { Build, HoldDecel, Release, HoldLow, BuildAccel, HoldHigh, SlowBuild };

/// The evolving state, apart from the parameters.
struct RuleBasedAbsState {
  AbsCyclePhase phase = AbsCyclePhase::Build;
  double torque = 0.0;         ///< brake torque let through, N m
  double time_in_phase = 0.0;  ///< s, since the last phase change (including this tick)
  double wheel_accel = 0.0;    ///< a_w as used on the last tick (filtered), m/s^2
  double prev_wheel_speed = 0.0;  ///< r w of the last tick, m/s
  bool has_prev = false;       ///< a previous sample exists
  double edge_speed = 0.0;     ///< tooth_length: the reading at its last change, m/s
  double edge_accel = 0.0;     ///< tooth_length: a_w over the last edge period (before the filter), m/s^2
  double since_change = 0.0;   ///< tooth_length: time since the reading last changed, s
  double release_pressure = 0.0;  ///< build_limit: wheel-cylinder pressure when the last release began, Pa
  bool handed_back = false;  ///< latch_hand_back: fell below min_speed in this brake application
  double brake_mean = 0.0;  ///< hold_speed: mean brake applied above hold_speed, N m
  bool holding = false;     ///< hold_speed: below it, the brake is held
  bool hold_dump = false;   ///< hold_speed: holding, and dumping after a slip above 2 lambda (s_ref)
  bool active = false;         ///< regulating on the last tick
  int cycles = 0;              ///< releases started since the last activation
};

class RuleBasedAbs final : public WheelController {
 public:
  explicit RuleBasedAbs(const RuleBasedAbsParams& p);
  void reset() override;
  /// brake_torque = the state's torque; phase Braking while regulating; slip_ref =
  /// lambda then (0 otherwise); mu_est = 0; control = min(T_driver, T_max) - torque
  /// (N m, >= 0). drive_torque passes the driver's demand.
  WheelCommand update(const WheelMeasurement& m, double dt) override;

  const RuleBasedAbsState& state() const { return st_; }
  const RuleBasedAbsParams& params() const { return p_; }

 private:
  void enter(AbsCyclePhase ph);
  void regulating(WheelCommand& out, double cap) const;  ///< a regulating tick's common outputs
  RuleBasedAbsParams p_;
  RuleBasedAbsState st_;
};

}  // namespace tl::ctrl
