// The adaptive sliding-mode controller of El Hadri, Cadiou and M'Sirdi,
// "Adaptive sliding mode control of vehicle traction" (sections 3-5), restated
// and derived in docs/controller.md. One instance per wheel.
//
// Controlled variable: the slip-velocity error x = e_vs = v_s - s_d v*  (eq. 12),
// v_s = v - r w, v* = max(v, r w). Plant form (eq. 18): dx/dt = pi + mu phi - b u.
//   braking  (eq. 15), T = T_b + u:  b = r/I
//   traction (eq. 17, the consistent (1 + s_d) form), T = u:  b = (1 + s_d) r / I
// Law (eq. 19): u = (pi_hat + mu_hat phi_hat + K sw(x)) / b_hat,
// adaptation: d mu_hat/dt = phi_hat x / lambda, mu_hat projected on [mu_min, mu_max].
// sw is sign() followed by a first-order low-pass filter on u (the paper) or
// sat(x / width) (a boundary layer).
#pragma once

#include <optional>

#include "tractionlab/controllers/controller.hpp"
#include "tractionlab/tire/magic_formula.hpp"

namespace tl::ctrl {

/// The controller's model of the plant (its own, possibly wrong, numbers).
struct WheelModel {
  double mass = 400.0;            ///< M, mass carried by the wheel, kg
  double wheel_inertia = 1.3;     ///< I, kg m^2
  double wheel_radius = 0.3;      ///< r, m
  double air_drag = 0.3;          ///< c_air, N s^2/m^2
  double c1 = 0.01;               ///< rolling resistance eta = c1 + c2 v^2, 1
  double c2 = 6.5e-6;             ///< s^2/m^2
  double viscous_friction = 0.0;  ///< f_w, N m s
  double gravity = 9.81;          ///< m/s^2; F_z_hat = M g
  tire::LongitudinalParams tire{};  ///< nominal curve F_x0(s; mu0, F_z), read with linear similarity (eq. 10)
};

enum class Smoothing { LowPass, BoundaryLayer };

struct AdaptiveSmcParams {
  WheelModel model{};           ///< the plant's true values; the controller uses them times (1 + model_error)
  double model_error = 0.25;    ///< relative error of every model parameter and of T_b, 1 (paper: 25 %)
  std::optional<double> slip_ref_braking = 0.15;   ///< s_d > 0 for ABS, 1; empty: no ABS law
  std::optional<double> slip_ref_traction;         ///< s_d < 0 for TCS, 1; empty: no TCS law
  std::optional<double> K = 200.0;  ///< sliding gain, m/s^2; empty: eq. (20) each tick from the bounds
  double lambda = 100.0;        ///< adaptation gain of V = x^2/2 + (lambda/2)(mu - mu_hat)^2: d mu_hat/dt = phi_hat x / lambda, m^2/s^3
  double mu_min = 0.05;         ///< projection bounds on mu_hat, 1
  double mu_max = 1.2;          ///< 1
  std::optional<double> mu_init;  ///< initial mu_hat, 1; empty: sqrt(mu_min mu_max) (eq. 22)
  /// Adaptation gain of a lumped disturbance d_hat in dx/dt = pi + mu phi + d - b u, s^2:
  /// d d_hat/dt = x / lambda_d, projected on [-Pi, Pi], frozen while the brake request is
  /// saturated the way x pushes it; empty: no d_hat (the paper's law, exactly).
  std::optional<double> lambda_d;
  /// Braking: the regressor phi_hat (and the tire force mu_hat phi_hat) read at
  /// max(s, regressor_slip_min), 1; a braked wheel's tire cannot drive the car, so a sensed
  /// slip below it is sensor error; empty: at the sensed slip (the paper).
  std::optional<double> regressor_slip_min;
  /// The regressor phi_hat (in the law and in the adaptation) read at the sensed slip, but never
  /// at less slip than the reference: braking at max(s, s_d), traction at min(s, s_d). Below the
  /// reference the law's tire torque is the one that holds the wheel on the surface, so the tire's
  /// own slip stiffness stays in the loop instead of being cancelled by a delayed, quantised copy,
  /// and a sensed slip at or below 0 does not remove the brake; above it (past the peak) the law's
  /// tire torque falls with the tire's and releases (docs/controller.md); false: the paper's law.
  bool regressor_floor_at_reference = false;
  /// Speed v_c of the slip reference's low-speed reduction, m/s: s_d (v*) = s_d v*^2 / (v*^2 + v_c^2),
  /// a slip margin below the tire's peak that grows as the sensing and valve delays, counted in
  /// slip, grow at low speed (docs/controller.md); empty: s_d at every speed (the paper).
  std::optional<double> slip_ref_speed;
  /// Speed v_a of the adaptation's low-speed fade, m/s: the rates of mu_hat (and d_hat) times
  /// v*^2 / (v*^2 + v_a^2), as the sensed slip's error (edge period, quantisation) grows as 1 / v*
  /// (docs/controller.md); empty: the full rates at every speed (the paper).
  std::optional<double> adaptation_speed;
  /// Braking: the low-speed hold speed v_hold, m/s. Once the sensed v* falls below it the law
  /// stops modulating on the sensed slip (the ring's edge period is then longer than a fraction of
  /// the wheel-tire mode's period, so the slip it reads is aliased) and holds the brake at
  /// hold_fraction times the mean brake it commanded over the last hold_window above v_hold,
  /// capped at the tire capacity mu_hat F_z_hat r_hat and at the driver's demand; the law stays
  /// active (latched until its phase ends; docs/controller.md); empty: no hold (exactly as before).
  std::optional<double> hold_speed;
  double hold_fraction = 0.9;   ///< fraction of the learned mean brake that is held, 1 (with hold_speed)
  double hold_window = 0.1;     ///< time constant of the learned mean brake, s (with hold_speed)
  /// Braking, during the hold: the sensed slip s = (v_ref - r w) / v* above which the held brake
  /// is more than the tire carries (a wheel running into lock, not the ring's aliased ripple):
  /// the brake is released (0 N m) until s is back below it, and the held level is lowered once
  /// per release to hold_fraction times itself (docs/controller.md, "Low-speed hold"); empty:
  /// the hold is never released (exactly as before).
  std::optional<double> hold_release_slip;
  Smoothing smoothing = Smoothing::LowPass;
  double filter_cutoff = 30.0;  ///< low-pass cut-off on u, Hz
  double boundary_layer = 0.2;  ///< width of sat(x / width), m/s
  /// Wheel travel between two wheel-speed sensor edges, 2 pi r / teeth, m: the layer widens to
  /// boundary_layer + (2 K / pi) travel / v*, as the ring's edge period travel / v* adds to the
  /// loop's delay; empty: a fixed width (exactly as before).
  std::optional<double> boundary_layer_travel;
  double max_brake_torque = 5000.0;  ///< T_max, N m: the brake torque stays in [0, T_max]
  // Activation: a time window if set, otherwise automatic.
  std::optional<double> active_from;  ///< s
  std::optional<double> active_until; ///< s
  double auto_threshold = 10.0;   ///< automatic: a demand above this engages its law, N m
  double min_speed = 1.0;         ///< no regulation below this v* = max(v, r w), m/s
};

/// The scenario keys of this law (controller.type: adaptive_smc), for the loader,
/// the docs and validate(); V is a field visitor (src/scenario/fields.hpp). The
/// references (slip_ref, slip_ref_traction), min_speed, the model and T_max are
/// set by the scenario (scenario.hpp), shared with the other laws.
template <class V>
void describe(V& v, AdaptiveSmcParams& p) {
  v.positive_or_auto("K", p.K, "m/s^2", "sliding gain; auto: eq. (20) every tick from the model-error bounds");
  v.positive("lambda", p.lambda, "m^2/s^3", "adaptation gain: d mu_hat/dt = phi_hat x / lambda");
  v.choice("smoothing", p.smoothing,
           {{"low_pass", Smoothing::LowPass, "first-order low-pass of u at filter_cutoff"},
            {"boundary_layer", Smoothing::BoundaryLayer, "sign(x) replaced by sat(x / boundary_layer)"}},
           "how the discontinuous term is smoothed");
  v.positive("filter_cutoff", p.filter_cutoff, "Hz", "cut-off of the low-pass on u");
  v.positive("boundary_layer", p.boundary_layer, "m/s", "width of sat(x / width)");
  v.positive("boundary_layer_travel", p.boundary_layer_travel, "m",
             "wheel travel per sensor edge (2 pi r / teeth): the layer widens by (2 K / pi) travel / v*; unset: fixed");
  v.window_or_auto("active", p.active_from, p.active_until, "s",
                   "[t_on, t_off]: the law regulates only then; auto: while the driver's demand exceeds auto_threshold");
  v.open("model_error", p.model_error, -1.0, 10.0, "1", "relative error of every model parameter and of T_b (paper: 0.25)");
  v.positive("mu_min", p.mu_min, "1", "lower projection bound on mu_hat");
  v.positive("mu_max", p.mu_max, "1", "upper projection bound on mu_hat");
  v.positive("mu_init", p.mu_init, "1", "initial mu_hat; default sqrt(mu_min mu_max) (eq. 22)");
  v.positive("lambda_d", p.lambda_d, "s^2",
             "adaptation gain of a lumped disturbance: d d_hat/dt = x / lambda_d on [-Pi, Pi], frozen while the "
             "request saturates; unset: none, the paper's law (docs/controller.md)");
  v.open("regressor_slip_min", p.regressor_slip_min, -1.0, 1.0, "1",
         "braking: phi_hat read at max(s, this) (0: a braked tire does not drive; a lower sensed slip is sensor "
         "error); unset: at the sensed slip, the paper");
  v.flag("regressor_floor_at_reference", p.regressor_floor_at_reference,
         "phi_hat read at max(s, s_d) braking, min(s, s_d) traction: below the reference the law keeps the tire "
         "torque that holds the surface instead of cancelling the tire's stiffness with a delayed copy "
         "(docs/controller.md); false: at the sensed slip, the paper");
  v.positive("slip_ref_speed", p.slip_ref_speed, "m/s",
             "low-speed reduction of the slip reference: s_d v*^2 / (v*^2 + slip_ref_speed^2); unset: s_d at every speed");
  v.positive("adaptation_speed", p.adaptation_speed, "m/s",
             "low-speed fade of the adaptation: the rates of mu_hat and d_hat times v*^2 / (v*^2 + adaptation_speed^2); "
             "unset: full rates");
  v.positive("hold_speed", p.hold_speed, "m/s",
             "braking: below this v* hold the brake at hold_fraction of its mean over the last hold_window "
             "(capped at mu_hat F_z r) instead of modulating on the aliased sensed slip; unset: no hold");
  v.open("hold_fraction", p.hold_fraction, 0.0, 1.0, "1", "fraction of the learned mean brake held below hold_speed");
  v.positive("hold_window", p.hold_window, "s", "time constant of the learned mean brake (with hold_speed)");
  v.open("hold_release_slip", p.hold_release_slip, 0.0, 1.0, "1",
         "during the hold: a sensed slip above this releases the brake until it is back below, and lowers the held "
         "level to hold_fraction of itself; unset: never released");
  v.nonneg("auto_threshold", p.auto_threshold, "N m", "automatic activation: a demand above this engages the law");
  v.rule({"mu_max"}, false, [&] { return p.mu_max > p.mu_min; }, "'{P}.mu_max' must be greater than mu_min");
  v.rule({"mu_init"}, true, [&] { return !p.mu_init || (*p.mu_init >= p.mu_min && *p.mu_init <= p.mu_max); },
         "'{P}.mu_init' must lie in [mu_min, mu_max]");
}

/// The evolving state, apart from the parameters.
struct AdaptiveSmcState {
  double mu_hat = 0.0;     ///< theta_hat, 1
  double u_filtered = 0.0; ///< low-passed control, N m
  double d_hat = 0.0;      ///< lumped disturbance estimate (lambda_d set), m/s^2; 0 otherwise
  Phase last_phase = Phase::Inactive;
  double brake_mean = 0.0;  ///< mean brake commanded above hold_speed (hold_speed set), N m
  bool holding = false;     ///< below hold_speed: the brake is held (hold_speed set)
  bool hold_dump = false;   ///< holding, and released after a sensed slip above hold_release_slip
};

/// Terms of eq. (18) evaluated with the controller's model for one tick.
struct SmcTerms {
  double x = 0.0;        ///< e_vs, m/s
  double pi_hat = 0.0;   ///< m/s^2
  double phi_hat = 0.0;  ///< m/s^2 per unit mu
  double b_hat = 0.0;    ///< 1/(kg m)
  double Pi = 0.0;       ///< bound on |pi - pi_hat|, m/s^2
  double Phi = 0.0;      ///< bound on |phi - phi_hat|, m/s^2
  double beta_b = 1.0;   ///< b in [b_hat / beta_b, b_hat beta_b], 1
  double K20 = 0.0;      ///< the gain eq. (20) asks for, m/s^2
};

class AdaptiveSmc final : public WheelController {
 public:
  explicit AdaptiveSmc(const AdaptiveSmcParams& p);
  void reset() override;
  WheelCommand update(const WheelMeasurement& m, double dt) override;

  const AdaptiveSmcState& state() const { return st_; }
  const WheelModel& estimated_model() const { return hat_; }
  /// The terms of eq. (15) or (17) for a measurement, without changing the state.
  SmcTerms terms(const WheelMeasurement& m, Phase phase, double s_d) const;

 private:
  AdaptiveSmcParams p_;
  WheelModel hat_;  ///< p_.model scaled by (1 + model_error)
  double beta_ = 1.0;  ///< each parameter lies in [p_hat / beta, p_hat beta]
  double beta3_ = 1.0, beta4_ = 1.0;  ///< std::pow(beta, 3), std::pow(beta, 4), once
  // Per-run constants of terms(), each the same double the expression gives every tick:
  double beta2_ = 1.0;                     ///< beta * beta
  double beta1m_ = 0.0, beta2m_ = 0.0;     ///< beta - 1, beta * beta - 1
  double beta3m_ = 0.0, beta4m_ = 0.0;     ///< beta3_ - 1, beta4_ - 1
  double beta2_mu_max_ = 0.0;              ///< (beta * beta) * mu_max
  double torque_scale_ = 1.0;              ///< 1 + model_error
  double fz_hat_ = 0.0;                    ///< M_hat g, N
  double r2_over_i_ = 0.0, r_over_i_ = 0.0;  ///< r_hat^2 / I_hat, r_hat / I_hat
  double fw_over_i_ = 0.0;                 ///< f_w_hat / I_hat
  double neg_c1_g_ = 0.0;                  ///< -c1_hat * g
  double window_from_ = 0.0, window_until_ = 0.0;  ///< active_from / active_until, -inf / +inf if unset
  bool need_bounds_ = true;  ///< update() reads Pi or K20 (K auto or lambda_d set)
  template <bool kBounds>
  SmcTerms compute_terms(const WheelMeasurement& m, Phase phase, double s_d) const;
  double filter_dt_ = -1.0, filter_a_ = 0.0;  ///< the low-pass gain for the last tick length
  AdaptiveSmcState st_;
};

}  // namespace tl::ctrl
