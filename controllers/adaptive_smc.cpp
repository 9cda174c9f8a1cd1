#include "tractionlab/controllers/adaptive_smc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "low_speed_hold.hpp"

namespace tl::ctrl {
namespace {

double sign(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

/// The low-speed fade of slip_ref_speed and adaptation_speed: q v*^2 / (v*^2 + v_c^2), or q
/// itself where the key is unset.
double faded(double q, double vstar, const std::optional<double>& v_c) {
  return v_c ? q * (vstar * vstar) / (vstar * vstar + *v_c * *v_c) : q;
}

}  // namespace

AdaptiveSmc::AdaptiveSmc(const AdaptiveSmcParams& p) : p_(p) {
  // The controller's numbers: every model parameter off by the same relative
  // error (the paper: 25 %). The bounds it designs with are the box
  // [p_hat / beta, p_hat beta] with beta = max(1 + e, 1 / (1 + e)), so p_hat is the
  // geometric mean of its bounds (eq. 22) and the true value lies inside.
  const double f = 1.0 + p.model_error;
  hat_ = p.model;
  hat_.mass *= f;
  hat_.wheel_inertia *= f;
  hat_.wheel_radius *= f;
  hat_.air_drag *= f;
  hat_.c1 *= f;
  hat_.c2 *= f;
  hat_.viscous_friction *= f;
  beta_ = std::max(f, 1.0 / f);
  beta3_ = std::pow(beta_, 3);
  beta4_ = std::pow(beta_, 4);
  // Per-run constants of the tick (each the same double as the expression it replaces).
  beta2_ = beta_ * beta_;
  beta1m_ = beta_ - 1.0;
  beta2m_ = beta2_ - 1.0;
  beta3m_ = beta3_ - 1.0;
  beta4m_ = beta4_ - 1.0;
  beta2_mu_max_ = beta2_ * p.mu_max;
  torque_scale_ = 1.0 + p.model_error;
  fz_hat_ = hat_.mass * hat_.gravity;
  r2_over_i_ = hat_.wheel_radius * hat_.wheel_radius / hat_.wheel_inertia;
  r_over_i_ = hat_.wheel_radius / hat_.wheel_inertia;
  fw_over_i_ = hat_.viscous_friction / hat_.wheel_inertia;
  neg_c1_g_ = -hat_.c1 * hat_.gravity;
  window_from_ = p.active_from ? *p.active_from : -std::numeric_limits<double>::infinity();
  window_until_ = p.active_until ? *p.active_until : std::numeric_limits<double>::infinity();
  need_bounds_ = !p.K || p.lambda_d;
  reset();
}

void AdaptiveSmc::reset() {
  st_ = AdaptiveSmcState{};
  st_.mu_hat = p_.mu_init ? *p_.mu_init : std::sqrt(p_.mu_min * p_.mu_max);  // eq. (22)
}

// The terms of eq. (18); kBounds: also Pi, Phi and K20 (update() skips them where it reads
// none of them: K fixed and no lambda_d). The arithmetic is written term by term in the order
// of the sums (pi_hat and Pi add the five terms of eq. (15) / (17) one after the other).
template <bool kBounds>
SmcTerms AdaptiveSmc::compute_terms(const WheelMeasurement& m, Phase phase, double s_d) const {
  // Everything below is written in the measured signals v and r w: the wheel
  // rate appears only as r w, so the (wrong) r_hat does not enter the slip.
  const WheelModel& h = hat_;
  const double v = m.v;
  const double vw = m.wheel_speed;
  const double vstar = std::max(v, vw);
  const double g = h.gravity;
  const double eta = h.c1 + h.c2 * v * v;  // eq. (5)
  const double fz = fz_hat_;               // F_z_hat = M_hat g
  const double s = vstar > 0.0 ? (v - vw) / vstar : 0.0;  // eq. (6), measured
  // F_x0 per unit friction, forward positive (eq. 10 with the sign of -s).
  // With regressor_slip_min (braking only) the tire is read at max(s, regressor_slip_min).
  // With regressor_floor_at_reference, at no less slip than s_d (either phase; regressor_slip_min
  // then applies on top of it, braking).
  const double s_ref = !p_.regressor_floor_at_reference ? s : phase == Phase::Braking ? std::max(s, s_d) : std::min(s, s_d);
  const double s_tire = phase == Phase::Braking && p_.regressor_slip_min ? std::max(s_ref, *p_.regressor_slip_min) : s_ref;
  const double fx0 = -tire::nominal_force(h.tire, s_tire, fz) / h.tire.mu0;
  const double r2_over_i = r2_over_i_;
  const double r_over_i = r_over_i_;
  const double torque_hat = (m.drive_demand - m.brake_demand) * torque_scale_;  // T_b_hat, signed

  SmcTerms t;
  t.x = (v - vw) - s_d * vstar;  // eq. (12)
  // Each term of pi and phi is a monomial c * prod p_i^k_i of the uncertain
  // parameters; in the box its ratio to the estimate lies in [1/B, B] with
  // B = beta^(sum |k_i|), so |term - term_hat| <= |term_hat| (B - 1).
  double p0, p1, p2, p3, p4;  // the five terms; B = beta^2, beta, beta, beta^4, beta^2
  double phi_known = 0.0, phi_uncertain = 0.0;
  double pi0 = 0.0, Pi0 = 0.0;  // what the sums start from
  if (phase == Phase::Braking) {
    // eq. (15) with F_z = M g, so (1 - s_d)/M eta F_z = (1 - s_d) eta g.
    p0 = fw_over_i_ * vw;
    p1 = -(1.0 - s_d) * h.c1 * g;
    p2 = -(1.0 - s_d) * h.c2 * v * v * g;
    p3 = r2_over_i * eta * fz;
    p4 = -(1.0 - s_d) / h.mass * h.air_drag * v * v;
    pi0 = -r_over_i * torque_hat;
    if constexpr (kBounds) Pi0 = std::abs(pi0) * beta3m_;
    phi_known = (1.0 - s_d) / h.mass * fx0;
    phi_uncertain = r2_over_i * fx0;
    t.b_hat = r_over_i;
  } else {
    // eq. (17), the consistent (1 + s_d) form (docs/controller.md, section 5).
    const double k = 1.0 + s_d;
    p0 = k * fw_over_i_ * vw;
    p1 = neg_c1_g_;
    p2 = -h.c2 * v * v * g;
    p3 = k * r2_over_i * eta * fz;
    p4 = -h.air_drag * v * v / h.mass;
    phi_known = fx0 / h.mass;
    phi_uncertain = k * r2_over_i * fx0;
    t.b_hat = k * r_over_i;
  }
  t.pi_hat = pi0 + p0 + p1 + p2 + p3 + p4;
  // phi = (1 - s_d) g f(s) + (r^2 M / I) g f(s): the first part carries no
  // uncertain parameter once F_z = M g is written out.
  t.phi_hat = phi_known + phi_uncertain;
  t.beta_b = beta2_;  // b = r/I (times a known factor)
  if constexpr (kBounds) {
    t.Pi = Pi0 + std::abs(p0) * beta2m_ + std::abs(p1) * beta1m_ + std::abs(p2) * beta1m_ + std::abs(p3) * beta4m_ +
           std::abs(p4) * beta2m_;
    t.Phi = std::abs(phi_uncertain) * beta4m_;
    t.K20 = t.beta_b * t.Pi + beta2m_ * std::abs(st_.mu_hat * t.phi_hat + t.pi_hat) + beta2_mu_max_ * t.Phi;  // eq. (20)
  }
  return t;
}

SmcTerms AdaptiveSmc::terms(const WheelMeasurement& m, Phase phase, double s_d) const {
  return compute_terms<true>(m, phase, s_d);
}

WheelCommand AdaptiveSmc::update(const WheelMeasurement& m, double dt) {
  WheelCommand out;
  out.brake_torque = std::clamp(m.brake_demand, 0.0, p_.max_brake_torque);
  out.drive_torque = m.drive_demand;
  out.mu_est = st_.mu_hat;

  const double vstar = std::max(m.v, m.wheel_speed);
  Phase phase = Phase::Inactive;
  const bool in_window = m.t >= window_from_ && m.t < window_until_;  // -inf / +inf where unset
  if (in_window && vstar >= p_.min_speed) {
    if (p_.slip_ref_braking && m.brake_demand > p_.auto_threshold) {
      phase = Phase::Braking;
    } else if (p_.slip_ref_traction && m.drive_demand > p_.auto_threshold) {
      phase = Phase::Traction;
    }
  }
  if (phase != st_.last_phase) {  // a law starts from the driver's torque
    st_.u_filtered = 0.0;
    st_.d_hat = 0.0;  // the lumped error of one phase's model is not the other's
    st_.brake_mean = 0.0;
    st_.holding = false;
    st_.hold_dump = false;
  }
  st_.last_phase = phase;
  if (phase == Phase::Inactive) return out;

  const double s_d0 = phase == Phase::Braking ? *p_.slip_ref_braking : *p_.slip_ref_traction;
  const double s_d = faded(s_d0, vstar, p_.slip_ref_speed);
  if (p_.hold_speed && phase == Phase::Braking) {
    // Low-speed hold (docs/controller.md): below v_hold the ring's edge period exceeds a fraction
    // of the wheel-tire mode's period and the sensed slip is aliased; the law then holds a brake
    // it learned while it could see, below the tire's capacity, instead of modulating on it.
    // Latched: the aliased wheel speed cannot switch it back. mu_hat and d_hat are frozen.
    if (hold_engaged(st_.holding, st_.brake_mean, vstar, *p_.hold_speed)) {
      const double capacity = st_.mu_hat * hat_.mass * hat_.gravity * hat_.wheel_radius;
      // With hold_release_slip: a wheel running into lock under the held brake is released until
      // it spins back up, and the level held from then on is hold_fraction lower (held_brake).
      const double held =
          p_.hold_release_slip
              ? held_brake(st_.brake_mean, st_.hold_dump, p_.hold_fraction, (m.v - m.wheel_speed) / vstar,
                           *p_.hold_release_slip, *p_.hold_release_slip)
              : p_.hold_fraction * st_.brake_mean;
      out.brake_torque = std::clamp(std::min({held, capacity, m.brake_demand}), 0.0, p_.max_brake_torque);
      out.phase = phase;
      out.slip_ref = s_d;
      out.mu_est = st_.mu_hat;
      out.control = m.brake_demand - out.brake_torque;
      return out;
    }
  }

  const SmcTerms t = need_bounds_ ? compute_terms<true>(m, phase, s_d) : compute_terms<false>(m, phase, s_d);
  const double K = p_.K ? *p_.K : t.K20;
  // The layer: fixed, or widened by the sensor ring's edge period travel / v*, which adds to
  // the loop's delay tau: K tau / width stays at the delay margin pi / 2 of the first-order
  // loop inside the layer when width grows by (2 K / pi) travel / v* (docs/controller.md).
  // (At v* = 0, possible only with min_speed 0, the edges stop: an infinite layer, sw = 0.)
  const double width =
      !p_.boundary_layer_travel ? p_.boundary_layer
      : vstar > 0.0             ? p_.boundary_layer + 2.0 * K / std::numbers::pi * *p_.boundary_layer_travel / vstar
                                : std::numeric_limits<double>::infinity();
  const double sw = p_.smoothing == Smoothing::LowPass ? sign(t.x) : std::clamp(t.x / width, -1.0, 1.0);
  // eq. (19); with lambda_d, plus the lumped disturbance estimate d_hat (0 otherwise).
  const double u = p_.lambda_d ? (t.pi_hat + st_.mu_hat * t.phi_hat + st_.d_hat + K * sw) / t.b_hat
                               : (t.pi_hat + st_.mu_hat * t.phi_hat + K * sw) / t.b_hat;

  // Adaptation d mu_hat/dt = phi_hat x / lambda, with projection on [mu_min, mu_max].
  // With adaptation_speed, the rates fade as v*^2 / (v*^2 + v_a^2) at low speed.
  const double dt_adapt = faded(dt, vstar, p_.adaptation_speed);
  st_.mu_hat = std::clamp(st_.mu_hat + dt_adapt * t.phi_hat * t.x / p_.lambda, p_.mu_min, p_.mu_max);

  if (p_.smoothing == Smoothing::LowPass) {
    if (dt != filter_dt_) {  // the tick length is fixed in a run: the gain is computed once
      filter_dt_ = dt;
      filter_a_ = 1.0 - std::exp(-2.0 * std::numbers::pi * p_.filter_cutoff * dt);
    }
    st_.u_filtered += filter_a_ * (u - st_.u_filtered);
  } else {
    st_.u_filtered = u;
  }
  const double uf = st_.u_filtered;

  if (p_.lambda_d) {
    // d d_hat/dt = x / lambda_d (V = x^2/2 + (lambda/2) mu~^2 + (lambda_d/2) d~^2), projected on
    // the model's own bound |pi - pi_hat| <= Pi. Conditional integration: no update while the
    // command is held at a limit in the direction x pushes it (x > 0 raises u: braking, the
    // brake already at 0; traction, the drive at the driver's demand; x < 0 lowers u: braking,
    // the brake at or above the driver's demand, which the modulator's source cannot exceed;
    // traction, the brake at T_max), so d_hat cannot wind up while the actuator cannot follow.
    const bool braking = phase == Phase::Braking;
    const bool held_low = t.x > 0.0 && (braking ? m.brake_demand - uf <= 0.0 : uf >= std::max(m.drive_demand, 0.0));
    const bool held_high = t.x < 0.0 && (braking ? uf <= 0.0 : -uf >= p_.max_brake_torque);
    if (!held_low && !held_high) st_.d_hat = std::clamp(st_.d_hat + dt_adapt * t.x / *p_.lambda_d, -t.Pi, t.Pi);
  }

  out.phase = phase;
  out.slip_ref = s_d;
  out.mu_est = st_.mu_hat;
  out.control = uf;
  if (phase == Phase::Braking) {
    // T = T_b + u (eq. 15): the brake carries T_b + u; brakes only retard.
    out.brake_torque = std::clamp(m.brake_demand - uf, 0.0, p_.max_brake_torque);
    if (p_.hold_speed)  // the mean brake the hold learns (exponential, time constant hold_window)
      hold_learn(st_.brake_mean, out.brake_torque, dt, p_.hold_window);
  } else {
    // T = u (eq. 17): the engine torque is cut to u (never above the driver's
    // demand); a negative u is applied by the brake.
    out.drive_torque = std::clamp(uf, 0.0, std::max(m.drive_demand, 0.0));
    out.brake_torque = std::clamp(-uf, 0.0, p_.max_brake_torque);
  }
  return out;
}

}  // namespace tl::ctrl
