#include "tractionlab/plant/force_element.hpp"

#include <algorithm>
#include <cmath>

namespace tl {
namespace {

// Smooth sign: v / rr_speed clipped to [-1, 1].
double fade(double v, double speed) { return std::clamp(v / speed, -1.0, 1.0); }

// The element (force_element.hpp), with or without the lateral channel. One body for
// both so that the quarter car and the car run the same arithmetic; kLateral only adds
// the lateral slip, the combined-slip forces and the lateral damping.
// Inlined into each caller (the quarter car's call passes its kinematics in registers).
template <bool kLateral>
[[gnu::always_inline]] inline ContactForces element(const QuarterCarParams& p, const LateralChannel* lc, ContactState& cs,
                      const ContactKinematics& k, double brake_capacity, double drive_torque) {
  tire::TransientState& ts = cs.transient;
  const double fz = k.fz, mu = k.mu, dt = k.dt, v_s = k.v_s, v_ref = k.v_ref;
  ContactForces f;

  // Below v_low the transient slips are bounded by what the standstill patch can hold
  // (adhesion limits, tire/transient.hpp): F_peak / C_kappa, and F_y,peak / C_alpha.
  // A .tir tire gives them at zero slip: mu_x F_z, K_xk, mu_y F_z, K_ya.
  const bool low = v_ref < p.transient.v_low && fz > 0.0;
  // (The quarter car needs only the longitudinal channel: tir_fx, the same doubles.)
  struct {
    double mux = 0.0, muy = 0.0, kxk = 0.0, kya = 0.0;
  } mf0;
  if (p.tir && low) {
    if constexpr (kLateral) {
      const tire::MfOutput o = tir_longitudinal(p, 0.0, fz, k.v, mu);
      mf0 = {o.mux, o.muy, o.kxk, o.kya};
    } else {
      const tire::MfLongitudinal o = tir_fx(p, 0.0, fz, k.v, mu, cs.mf_memo);
      mf0.mux = o.mux;
      mf0.kxk = o.kxk;
    }
  }
  double s_adh = 1.0;
  if (low && p.tir) s_adh = mf0.kxk > 0.0 ? std::min(1.0, std::abs(mf0.mux) * fz / mf0.kxk) : 1.0;
  else if (low) s_adh = tire::adhesion_slip(p.tire, fz, mu);
  tire::advance(ts, p.transient, v_s, v_ref, dt, s_adh);

  if constexpr (kLateral) {
    // sigma_y ds_y/dt + V* s_y = -v_y: the same relaxation, with its own adhesion limit
    // rising by 10 per v_low (it never binds at speed, where |s_y| << 10).
    tire::relax(cs.lat_slip, -k.v_y, v_ref, lc->sigma_y, dt);
    if (low) {
      const double ca = p.tir ? std::abs(mf0.kya) : tire::cornering_stiffness(lc->lat, fz, mu);
      const double fyp = p.tir ? std::abs(mf0.muy) * fz : tire::lateral_peak_force(lc->lat, fz, mu);
      const double adh = ca > 0.0 ? std::min(1.0, fyp / ca) : 1.0;
      const double lim = adh + 10.0 * v_ref / p.transient.v_low;
      cs.lat_slip = std::clamp(cs.lat_slip, -lim, lim);
    }
    f.alpha = std::atan(cs.lat_slip);
  }

  // The steady force at the transient slips: the pure curve, or combined slip (a .tir:
  // MF 6.1's own, at alpha_MF = -alpha, its ISO slip angle being the opposite sign).
  double fx = 0.0, fy = 0.0;
  if (fz > 0.0) {
    if constexpr (kLateral) {
      if (p.tir) {
        const tire::MfOutput out = tir_combined(p, ts.force_slip, -f.alpha, fz, k.v, mu);
        fx = out.fx;
        fy = out.fy;
      } else {
        const tire::PlanarForces pf =
            tire::combined_forces(p.tire, lc->lat, lc->comb, lc->peaks, ts.force_slip, f.alpha, fz, mu);
        fx = pf.fx;
        fy = pf.fy;
      }
    } else {
      fx = p.tir ? tir_fx(p, ts.force_slip, fz, k.v, mu, cs.mf_memo).fx : tire::fx(p.tire, ts.force_slip, fz, mu);
    }
    // Low-speed damping, implicit (tire/transient.hpp), capped by friction. The
    // longitudinal slip speed moves the reduced mass while the wheel turns, the vehicle
    // alone while the brake holds it; the lateral one the vehicle's corner.
    const double c_low = tire::low_speed_damping(p.transient, v_ref);
    const double cx = ts.sliding ? 0.0 : c_low;  // a sliding patch: friction alone
    double cy = 0.0;
    if constexpr (kLateral) cy = lc->c_lat * (c_low / std::max(p.transient.damping, 1e-300));
    if (cx > 0.0 || cy > 0.0) {
      double peak = 0.0, cap = 0.0;
      if constexpr (kLateral) {
        peak = p.tir ? std::max(std::abs(mf0.mux), std::abs(mf0.muy)) * fz : tire::peak_force(p.tire, fz, mu);
        cap = std::max(std::hypot(fx, fy), peak);
      } else {
        peak = p.tir ? std::abs(mf0.mux) * fz : tire::peak_force(p.tire, fz, mu);
        cap = std::max(std::abs(fx), peak);
      }
      const double m_d = cs.wheel_held ? k.mass : k.reduced_mass;
      if (cx > 0.0) fx = tire::damped_force(fx, v_s, cx, dt, m_d, cap);
      if constexpr (kLateral) {
        if (cy > 0.0) fy = tire::damped_force(fy, k.v_y, cy, dt, k.mass, cap);
      }
    }
  }
  f.fx = fx;
  f.fy = fy;

  // Rolling resistance (eqs. 4-5), at the patch as F_x: its moment about the axle has
  // the lever arm. Then the brake: the torque that stops the wheel this step, capped.
  f.f_rr = (p.c1 + p.c2 * k.v * k.v) * fz * fade(k.v, p.rr_speed);
  f.f_rr_vehicle = p.rr_paper_form ? f.f_rr : 0.0;
  f.torque_other = drive_torque - p.viscous * k.omega - k.lever * f.f_rr - k.lever * f.fx;  // eq. (1) without the brake
  f.brake = brake_friction_torque(k.omega, f.torque_other, p.inertia, brake_capacity, dt);
  const double hold = -p.inertia * (k.omega + dt * f.torque_other / p.inertia) / dt;
  cs.wheel_held = brake_capacity > 0.0 && std::abs(hold) <= brake_capacity;
  return f;
}

}  // namespace

ContactForces force_element(const QuarterCarParams& p, ContactState& cs, const ContactKinematics& k,
                            double brake_capacity, double drive_torque) {
  return element<false>(p, nullptr, cs, k, brake_capacity, drive_torque);
}

ContactForces force_element(const QuarterCarParams& p, const LateralChannel& lc, ContactState& cs,
                            const ContactKinematics& k, double brake_capacity, double drive_torque) {
  return element<true>(p, &lc, cs, k, brake_capacity, drive_torque);
}

ContactForces force_element(const QuarterCarParams& p, ContactState& cs, double v, double omega, double fz,
                            double mu, double brake_capacity, double drive_torque, double dt) {
  ContactKinematics k;
  set_slip_speeds(k, v, p.radius * omega);
  k.omega = omega;
  k.fz = fz;
  k.mu = mu;
  k.dt = dt;
  k.mass = p.mass;
  k.reduced_mass = 1.0 / (1.0 / p.mass + p.radius * p.radius / p.inertia);
  k.lever = p.radius;
  ContactForces f = element<false>(p, nullptr, cs, k, brake_capacity, drive_torque);
  f.f_air = p.air_drag * v * v * fade(v, p.rr_speed);  // eq. (3)
  return f;
}

double brake_friction_torque(double omega, double torque_other, double inertia, double capacity, double dt) {
  const double omega_free = omega + dt * torque_other / inertia;  // spin at the end of the step without brake
  const double hold = -inertia * omega_free / dt;                  // the torque that ends the step at rest
  return std::clamp(hold, -capacity, capacity);
}

}  // namespace tl
