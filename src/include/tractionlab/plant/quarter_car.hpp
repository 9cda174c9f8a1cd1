// The quarter car's force element, shared by both plants so that they differ
// only in how they integrate. Paper eqs. (1)-(5):
//   I dw/dt = T - f_w w - r F_rr - r F_x,    M dv/dt = F_x - F_rr - F_air,
//   F_air = c_air v^2,  F_rr = eta(v) F_z,  eta = c1 + c2 v^2.
// The paper counts the rolling resistance twice over: as a force on the vehicle
// and as a moment r F_rr on the wheel, so a free-rolling wheel loses 2 F_rr
// (the wheel moment comes back to the vehicle through the tire force). Form
// `paper` (the default, the reference) keeps its equations: F_rr at the hub plus
// the moment r F_rr. Form `moment` is the textbook one (Pacejka, Gillespie):
// only the moment r F_rr = eta F_z r on the wheel.
// Below rr_speed the signs of F_rr and F_air fade linearly to 0, so a vehicle at
// rest is not pushed backwards.
// The force element itself (transient slip, tire curve, low-speed damping, rolling
// resistance, brake) is plant/force_element.hpp, shared with the car.
#pragma once

#include "tractionlab/scenario/scenario.hpp"
#include <cmath>
#include <memory>

#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/magic_formula.hpp"
#include "tractionlab/tire/mf61.hpp"
#include "tractionlab/tire/transient.hpp"

namespace tl {

struct QuarterCarParams {
  double mass = 400.0;          ///< M, kg
  double wheel_mass = 20.0;     ///< kg (part of M)
  double inertia = 1.3;         ///< I, kg m^2
  double radius = 0.3;          ///< r, m
  double air_drag = 0.3;        ///< c_air, N s^2/m^2
  double c1 = 0.01;             ///< 1
  double c2 = 6.5e-6;           ///< s^2/m^2
  bool rr_paper_form = true;    ///< F_rr also acts on the vehicle (eq. 2), not only as the wheel moment (eq. 1)
  double viscous = 0.0;         ///< f_w, N m s
  double gravity = 9.81;        ///< m/s^2
  double rr_speed = 0.05;       ///< m/s: F_rr and F_air fade in over |v| < rr_speed
  double kz = 2.0e5;            ///< tire vertical stiffness, N/m
  double cz = 0.0;              ///< tire vertical damping, N s/m
  tire::LongitudinalParams tire{};
  tire::TransientParams transient{};
  /// tire.model tir: the MF 6.1 file (null: the eq. (9) curve `tire`), its pressure (Pa,
  /// 0: INFLPRES) and options (the MF's own low-speed model off: the transient slip and
  /// the low-speed damping above do that; mu_ratio is set per call from mu / tire.mu0).
  std::shared_ptr<const tire::TirFile> tir;
  double tir_pressure = 0.0;
  tire::MfOptions mf{};
};

/// The MF 6.1 operating point of a .tir tire at the paper's slip s (positive braking):
/// kappa = kappa_from_slip(s), alpha = gamma = 0, vx = |v| (the slip already carries
/// the direction of travel), road friction mu / p.tire.mu0.
tire::MfOutput tir_longitudinal(const QuarterCarParams& p, double s, double fz, double v, double mu);
/// Its fx, mux and kxk alone (tire::evaluate_longitudinal: the same doubles, a third of the work).
tire::MfLongitudinal tir_fx(const QuarterCarParams& p, double s, double fz, double v, double mu);
namespace quarter_car_detail {
/// The .tir tire's pure longitudinal point at slip s (paper's sign), load fz, speed v and
/// road mu (both tir_fx overloads): kappa = kappa_from_slip(s), vx = |v|, the pressure,
/// the options with mu_ratio = mu / mu0.
struct TirPoint {
  tire::MfInput in;
  tire::MfOptions o;
  TirPoint(const QuarterCarParams& p, double s, double fz, double v, double mu) : o(p.mf) {
    in.fz = fz;
    in.kappa = tire::kappa_from_slip(s);
    in.vx = std::abs(v);
    in.pressure = p.tir_pressure;
    o.mu_ratio = mu / p.tire.mu0;
  }
};
}  // namespace quarter_car_detail
/// The same with the caller's memo of the load terms (tire::MfLoadMemo: the same doubles).
/// Inline: the quarter car's element calls it each step, mostly with the memo's inputs.
inline tire::MfLongitudinal tir_fx(const QuarterCarParams& p, double s, double fz, double v, double mu,
                                   tire::MfLoadMemo& memo) {
  const quarter_car_detail::TirPoint t(p, s, fz, v, mu);
  return tire::evaluate_longitudinal(*p.tir, t.in, t.o, memo);
}
/// The same at the MF 6.1 (ISO) slip angle alpha_mf, rad: the combined-slip operating point of a car's wheel.
tire::MfOutput tir_combined(const QuarterCarParams& p, double s, double alpha_mf, double fz, double v, double mu);

QuarterCarParams quarter_car_params(const Scenario& sc);
/// The same with the tire `t` (the car's rear axle: sc.rear_tire()).
QuarterCarParams quarter_car_params(const Scenario& sc, const TireSpec& t);

/// Kinematic slip (v - r w) / max(|v|, |r w|, 0.01 m/s), paper sign.
double kinematic_slip(double v, double wheel_speed);

}  // namespace tl
