#include "tractionlab/plant/quarter_car.hpp"

#include <algorithm>
#include <cmath>

namespace tl {
QuarterCarParams quarter_car_params(const Scenario& sc) { return quarter_car_params(sc, sc.tire); }

QuarterCarParams quarter_car_params(const Scenario& sc, const TireSpec& tire) {
  QuarterCarParams p;
  const auto& v = sc.vehicle;
  p.mass = v.mass;
  p.wheel_mass = v.wheel_mass;
  p.inertia = v.wheel_inertia;
  p.radius = v.wheel_radius;
  p.air_drag = v.air_drag;
  p.c1 = v.c1;
  p.c2 = v.c2;
  p.rr_paper_form = v.rr_paper_form;
  p.viscous = v.wheel_viscous_friction;
  p.kz = v.tire_vertical_stiffness;
  p.cz = v.tire_vertical_damping ? *v.tire_vertical_damping : 0.5 * 2.0 * std::sqrt(p.kz * p.mass);
  p.tire = tire.lon;
  p.transient = tire.transient;
  if (tire.is_tir()) {
    p.tir = tire.tir;
    p.tir_pressure = tire.tir_pressure.value_or(0.0);
    p.mf.low_speed = false;
    p.mf.friction = tire.road_friction;
  }
  if (tire.damping_auto && p.tir) {
    // As below, with the file's slip stiffness K_xk at the static load.
    const double fz = p.mass * p.gravity;
    const double ck = tir_longitudinal(p, 0.0, fz, 20.0, p.tire.mu0).kxk;
    p.transient.damping = tire::critical_damping(ck, p.transient.relaxation_length, p.mass);
  } else if (tire.damping_auto) {
    // Critical damping of the standstill patch spring C_kappa / sigma against the
    // vehicle mass (a braked car at rest rocks on it).
    const double fz = p.mass * p.gravity;
    const double ck = tire::slip_stiffness(p.tire, fz, p.tire.mu0);
    p.transient.damping = tire::critical_damping(ck, p.transient.relaxation_length, p.mass);
  }
  return p;
}

double kinematic_slip(double v, double wheel_speed) {
  const double ref = std::max({std::abs(v), std::abs(wheel_speed), 0.01});
  return (v - wheel_speed) / ref;  // eq. (6), floored at 1 cm/s so a vehicle at rest reads 0
}

tire::MfOutput tir_longitudinal(const QuarterCarParams& p, double s, double fz, double v, double mu) {
  return tir_combined(p, s, 0.0, fz, v, mu);
}


tire::MfLongitudinal tir_fx(const QuarterCarParams& p, double s, double fz, double v, double mu) {
  const quarter_car_detail::TirPoint t(p, s, fz, v, mu);
  return tire::evaluate_longitudinal(*p.tir, t.in, t.o);
}

tire::MfOutput tir_combined(const QuarterCarParams& p, double s, double alpha_mf, double fz, double v, double mu) {
  tire::MfInput in;
  in.fz = fz;
  in.kappa = tire::kappa_from_slip(s);
  in.alpha = alpha_mf;
  in.vx = std::abs(v);
  in.pressure = p.tir_pressure;
  tire::MfOptions o = p.mf;
  o.mu_ratio = mu / p.tire.mu0;
  return tire::evaluate(*p.tir, in, o);
}

}  // namespace tl
