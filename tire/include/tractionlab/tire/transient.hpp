// Low-speed treatment of the longitudinal tire force: transient (relaxation-
// length) slip plus low-speed damping, after Pacejka, Tire and Vehicle Dynamics
// (3rd ed., ch. 7, transient slip, and the low-speed damping of the MF-Tyre model): the contact patch is a longitudinal spring in
// series with the sliding rubber, so at a standstill the force comes from the
// patch deflection instead of from a slip ratio that divides by zero.
//
// State: the transient slip s_t (1), the patch deflection u = sigma * s_t (m).
//
//   sigma ds_t/dt + V* s_t = v_s,     v_s = v - r w (slip velocity, m/s),
//                                     V* = max(|v|, |r w|) (m/s)
//
// At speed s_t relaxes within sigma / V* seconds to the kinematic slip
// v_s / V* of eq. (6); at V* = 0 it integrates the slip velocity, so a braked
// wheel on a pushed vehicle behaves as a spring of stiffness C_kappa / sigma.
// The step is exact for v_s and V* held over dt (exponential update), so it is
// stable at any dt.
//
// Adhesion limit. The patch spring cannot hold more than friction allows: at a
// standstill its deflection is bounded by u_max = sigma F_peak / C_kappa, i.e.
// |s_t| <= s_adh = F_peak / C_kappa (= 1/(B C) for the direct form). Without the
// bound a wheel that slid to a stop would keep the sliding slip s_t = 1 as a
// deflection of sigma and spring the vehicle backwards. The bound rises
// linearly with V* to 1 at v_low, above which it never binds (|s| <= 1):
//   |s_t| <= s_adh + (1 - s_adh) min(1, V* / v_low).
//
// The bound limits the deflection, not the friction: while it binds the patch slides
// and the force is the sliding friction at the kinematic slip, F(v_s / V*) (a locked
// wheel: F(1)), not F at the bound (near the peak for s_adh ~ the peak slip). Where it
// does not bind the force is read at s_t (TransientState::force_slip).
//
// Force on the wheel, forward positive:
//
//   fx = clamp(-F(s_f; mu, Fz) - c_imp v_s, +-max(|F|, F_peak)),  s_f = force_slip,
//   and fx = -F(v_s / V*) without the damping while the patch slides at the bound,
//   c_low(V*) = c0 (1 + cos(pi V* / v_low)) / 2   for V* < v_low, else 0,
//   c_imp = c_low / (1 + c_low dt / m_d),
//
// the damping fading out smoothly by v_low, and taken implicitly (c_imp) so
// that it is stable at any step: m_d is the mass the slip velocity moves, the
// vehicle M when the brake holds the wheel, the reduced mass
// 1 / (1/M + r^2/I) when the wheel turns freely. c0 damps the standstill patch
// spring (stiffness k = C_kappa / sigma) against the vehicle:
// critical_damping() gives c0 = 2 zeta sqrt(k M).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tractionlab/tire/magic_formula.hpp"

namespace tl::tire {

struct TransientParams {
  double relaxation_length = 0.1;  ///< sigma, m (> 0)
  double v_low = 2.0;              ///< speed below which the damping fades in, m/s (> 0)
  double damping = 0.0;            ///< c0, N s/m (>= 0); 0 = no low-speed damping
};

struct TransientState {
  double slip = 0.0;        ///< transient slip s_t, paper sign (positive braking), 1
  /// The slip the force is read at, 1: s_t while the patch adheres; while the adhesion
  /// limit binds (the patch slides, |s_t| held at the bound with v_s pushing it further)
  /// the kinematic slip v_s / V* of eq. (6), so a sliding locked wheel gets F(1) down to
  /// rest instead of the force at the bound (advance() sets it).
  double force_slip = 0.0;
  /// The patch slides at the adhesion bound (force_slip is the kinematic slip): no
  /// low-speed damping then, which stands for the adhering patch's hysteresis (it
  /// would add c v_s to the sliding friction, up to the peak).
  bool sliding = false;
};

/// The relaxation sigma ds/dt + V* s = v_s over dt (s), exact for v_s (m/s) and V* (m/s)
/// held over the step (an exponential update; V* dt / sigma < 1e-9: s += v_s dt / sigma).
/// Both transient slips use it (the car's lateral one with v_s = -v_y, sigma = sigma_y).
inline void relax(double& slip, double v_s, double v_ref, double sigma, double dt) {
  // sigma ds/dt = v_s - V* s, solved exactly for v_s, V* constant over dt.
  const double a = v_ref / sigma;  // 1/s
  if (a * dt < 1e-9) {
    slip += v_s * dt / sigma;  // V* -> 0: the patch deflection integrates v_s
  } else {
    const double s_eq = v_s / v_ref;  // eq. (6) kinematic slip
    slip = s_eq + (slip - s_eq) * std::exp(-a * dt);
  }
}

/// The force f (N) with the implicit low-speed damping c_low (N s/m) on the slip speed
/// v_s (m/s) moving the mass m_d (kg) over dt (s), capped by friction (cap, N):
/// clamp(f - c_low / (1 + c_low dt / m_d) v_s, +-cap).
double damped_force(double f, double v_s, double c_low, double dt, double m_d, double cap);

/// Advance s_t over dt (s) with the slip velocity v_s = v - r w (m/s) and
/// reference speed V* = max(|v|, |r w|) (m/s) held constant over the step.
/// s_adh (1) bounds |s_t| at a standstill (see above); pass adhesion_slip().
inline void advance(TransientState& st, const TransientParams& p, double v_s, double v_ref, double dt, double s_adh) {
  relax(st.slip, v_s, v_ref, p.relaxation_length, dt);
  st.force_slip = st.slip;
  st.sliding = false;
  if (v_ref < p.v_low) {
    const double lim = s_adh + (1.0 - s_adh) * v_ref / p.v_low;  // adhesion limit of the patch deflection
    if (std::abs(st.slip) > lim) {
      // The deflection stops at the bound. Where the kinematic slip lies beyond it on
      // the same side the patch slides: the force is the sliding friction at v_s / V*.
      // Else (at rest, or the bound shrinking with V* over a state relaxing back) the
      // spring holds at the bound.
      st.slip = std::clamp(st.slip, -lim, lim);
      const double s_kin = v_ref > 0.0 ? v_s / v_ref : 0.0;
      st.sliding = s_kin * st.slip > 0.0 && std::abs(s_kin) > lim;
      st.force_slip = st.sliding ? s_kin : st.slip;
    }
  }
}

/// s_adh = F_peak / C_kappa on a road of friction mu, 1 (at most 1).
double adhesion_slip(const LongitudinalParams& tire, double fz_n, double mu);

/// Low-speed damping coefficient c_low(V*), N s/m.
inline double low_speed_damping(const TransientParams& p, double v_ref) {
  const double va = std::abs(v_ref);
  if (va >= p.v_low) return 0.0;
  return 0.5 * p.damping * (1.0 + std::cos(std::numbers::pi * va / p.v_low));
}

/// Force on the wheel at the patch, forward positive, N, from the transient slip;
/// dt (s) and m_d (kg) set the implicit damping.
double transient_fx(const LongitudinalParams& tire, const TransientParams& p, const TransientState& st,
                    double v_s, double v_ref, double fz_n, double mu, double dt, double m_d);

/// c0 = 2 zeta sqrt((C_kappa / sigma) m_eff), N s/m.
double critical_damping(double slip_stiffness_n, double relaxation_length_m, double m_eff_kg, double zeta = 1.0);

}  // namespace tl::tire
