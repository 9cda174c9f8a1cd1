#include "tractionlab/tire/transient.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tl::tire {

double damped_force(double f, double v_s, double c_low, double dt, double m_d, double cap) {
  return std::clamp(f - c_low / (1.0 + c_low * dt / m_d) * v_s, -cap, cap);  // implicit in v_s: stable at any dt
}

double adhesion_slip(const LongitudinalParams& tire, double fz_n, double mu) {
  const double ck = slip_stiffness(tire, fz_n, mu);
  if (!(ck > 0.0)) return 1.0;
  return std::min(1.0, peak_force(tire, fz_n, mu) / ck);
}

double transient_fx(const LongitudinalParams& tire, const TransientParams& p, const TransientState& st,
                    double v_s, double v_ref, double fz_n, double mu, double dt, double m_d) {
  const double f = fx(tire, st.force_slip, fz_n, mu);
  const double c_low = st.sliding ? 0.0 : low_speed_damping(p, v_ref);  // a sliding patch: friction alone
  if (c_low == 0.0) return f;
  // The damping stands in for the patch's own hysteresis; it may not push the
  // force past what friction can transmit.
  const double cap = std::max(std::abs(f), peak_force(tire, fz_n, mu));
  return damped_force(f, v_s, c_low, dt, m_d, cap);
}

double critical_damping(double slip_stiffness_n, double relaxation_length_m, double m_eff_kg, double zeta) {
  return 2.0 * zeta * std::sqrt(slip_stiffness_n / relaxation_length_m * m_eff_kg);
}

}  // namespace tl::tire
