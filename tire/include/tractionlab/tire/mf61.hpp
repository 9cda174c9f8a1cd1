// Magic Formula 6.1 steady-state tire (Pacejka, Tire and Vehicle Dynamics, 3rd ed.,
// ch. 4, eqs. 4.E1-4.E78) in the form of the open reference implementation MFeval
// (M. Furlan Tassara): pure slip Fx0, Fy0 with load, inflation pressure and camber
// dependence; combined slip through G_xa, G_yk and S_Vyk; aligning moment Mz
// (pneumatic trail t and residual torque Mzr, combined-slip form), overturning moment
// Mx, rolling resistance moment My; effective rolling and loaded radius. The
// equations, every point where MFeval departs from the book, and the MF 5.2 /
// PAC2002 and MF 6.2 differences are listed in docs/tire-mf61.md. Pure: no I/O.
//
// Conventions (those of MFeval, ISO-W axes: x forward along the wheel heading, y to
// the left, z up, at the contact point):
//  - kappa: longitudinal slip ratio, positive when DRIVING: kappa = -V_sx / |V_cx|
//    with V_sx = V_cx - Re omega. (The paper's slip s of magic_formula.hpp is positive
//    braking: kappa = kappa_from_slip(s), combined.hpp.)
//  - alpha: slip angle, rad, tan(alpha) = V_sy / |V_cx| (ISO: positive when the contact
//    point slides to the left, +y). With the usual negative PKY1 the force is then to
//    the right (fy < 0). NOTE: lateral.hpp's alpha = -atan(v_cy / |v_cx|) is the
//    opposite sign: alpha_here = -alpha_lateral_hpp for the same motion.
//  - gamma: inclination angle of the wheel plane, rad, in the file's (ISO-W) sign, as
//    MFeval takes it.
//  - alpha* = tan(alpha) sgn(V_cx), gamma* = sin(gamma); no turn slip (all zeta = 1);
//    A_mu = 1; lambda*_mu = lambda_mu / (1 + LMUV V_s / V0) (LMUV = 0 unless the file
//    gives it; MFeval always uses 0).
//  - Outputs: forces and moments on the tire at the contact point, ISO-W, N and N m.
#pragma once

#include <cstdint>

#include "tractionlab/tire/tir.hpp"

namespace tl::tire {

/// How the road friction mu / mu0 (MfOptions::mu_ratio) enters.
enum class RoadFriction {
  ScalingFactors,     ///< the MF's own way: LMUX and LMUY multiplied by mu/mu0 (every term that carries them)
  SimilarityLinear,   ///< F = (mu/mu0) F0(kappa, alpha): Fx, Fy, Mz (and mu, K) scaled, the slips unchanged
  SimilarityPacejka,  ///< F = (mu/mu0) F0((mu0/mu) kappa, alpha*: tan -> (mu0/mu) tan): slip stiffnesses kept
};

struct MfOptions {
  /// MFeval's low-speed model below VXLOW: kappa and alpha reduced linearly, the shifts
  /// S_Hx, S_Vx, S_Hy, S_Vy, S_Vyk and t, Mzr by the smooth factor, My interpolated.
  bool low_speed = true;
  /// Clamp Fz <= FZMAX, kappa to KPUMIN..KPUMAX, alpha to ALPMIN..ALPMAX, gamma to
  /// CAMMIN..CAMMAX, pressure to PRESMIN..PRESMAX; Fz >= FZMIN in Dt and Dr.
  bool clamp_inputs = true;
  /// The curvature factors E_x, E_y, E_t, E_xa, E_yk limited to <= 1.
  bool limit_curvature = true;
  /// alpha* = tan(alpha) sgn(V_cx) and gamma* = sin(gamma) (4.E3, 4.E4; MFeval's useMode
  /// tens digit 2). false: alpha* = alpha, gamma* = gamma and no sign change of F_y0 when
  /// V_cx < 0 (useMode tens digit 1, TNO's choice).
  bool use_alpha_star = true;
  RoadFriction friction = RoadFriction::ScalingFactors;
  /// Road friction relative to the road the file was fitted on, mu / mu0 (> 0; a value
  /// <= 0 or not finite gives no force and no moment).
  double mu_ratio = 1.0;
};

struct MfInput {
  double fz = 0.0;        ///< vertical load, N (negative: 0)
  double kappa = 0.0;     ///< longitudinal slip ratio, positive driving, 1
  double alpha = 0.0;     ///< slip angle, rad, ISO (see above)
  double gamma = 0.0;     ///< inclination angle, rad
  double vx = 0.0;        ///< forward speed of the wheel centre V_cx, m/s (must be set: 0 is a standstill)
  double pressure = 0.0;  ///< inflation pressure, Pa; 0: the file's INFLPRES
  double omega = 0.0;     ///< wheel spin, rad/s; 0: estimated from vx and kappa (as MFeval)
};

/// Intermediate terms, for tests and diagnostics (MF symbols; forces N, slips 1).
struct MfTerms {
  double fz = 0, kappa = 0, alpha = 0, gamma = 0, pressure = 0;  ///< the inputs after the low-speed model and clamping
  double dfz = 0, dpi = 0, alpha_star = 0, gamma_star = 0;
  double reduction = 1;  ///< the smooth low-speed factor (1 above VXLOW)
  double fx0 = 0, cx = 0, dx = 0, bx = 0, ex = 0, shx = 0, svx = 0;
  double fy0 = 0, cy = 0, dy = 0, by = 0, ey = 0, shy = 0, svy = 0, kyg0 = 0;
  double gxa = 1, gyk = 1, svyk = 0;
  double dt = 0, bt = 0, ct = 0, et = 0, dr = 0, br = 0, fy_prime = 0;
};

struct MfOutput {
  double fx = 0, fy = 0, fz = 0;  ///< forces, N (fz: the load the forces used)
  double mx = 0, my = 0, mz = 0;  ///< overturning, rolling resistance and aligning moment, N m
  double mux = 0, muy = 0;        ///< peak friction coefficients of the pure curves, 1
  double kxk = 0;                 ///< longitudinal slip stiffness dFx0/dkappa at kappa = -S_Hx, N
  double kya = 0;                 ///< cornering stiffness dFy0/dalpha* at alpha_y = 0, N/rad
  double t = 0, mzr = 0;          ///< pneumatic trail, m; residual torque, N m
  double omega = 0;               ///< wheel spin used (given or estimated), rad/s
  double effective_radius = 0;    ///< Re, m (NaN without VERTICAL_STIFFNESS)
  double loaded_radius = 0;       ///< Rl, m (NaN without VERTICAL_STIFFNESS)
  double deflection = 0;          ///< rho_z, m (NaN without VERTICAL_STIFFNESS)
  MfTerms terms;
};

/// Forces and moments of the tire `tire` for one operating point.
MfOutput evaluate(const TirFile& tire, const MfInput& in, const MfOptions& options = {});

/// The longitudinal part of evaluate(): the same fx, mux and kxk (bit for bit), without
/// the lateral force, the moments and the radii (the quarter car's per-step call).
struct MfLongitudinal {
  double fx = 0, mux = 0, kxk = 0;  ///< N, 1, N (as MfOutput)
};
MfLongitudinal evaluate_longitudinal(const TirFile& tire, const MfInput& in, const MfOptions& options = {});

/// The load-dependent terms of the longitudinal force (mu_x, C_x, D_x, K_xk, B_x, S_Hx and
/// S_Vx before the low-speed reduction, E_x's load factor, E_xa, B_xa's camber factor),
/// kept by a caller that evaluates one tire many times at a load that seldom changes (the
/// quarter car: F_z takes a few values over a manoeuvre). They are reused only where every
/// double they are computed from has the same bits (F_z, dpi, lambda*_mux, lambda'_mux,
/// gamma, gamma*, the parameter set, the MF version and the curvature limit), so the
/// result is the same doubles as without the memo. Empty when default-constructed.
struct MfLoadTerms {
  double mux, cx, dx, kxk, bx, shx, svx, ex_load, exa, bxa_load;  ///< no initialisers: a local is written whole
};
struct MfLoadMemo {
  const void* params = nullptr;  ///< the MfParams of the stored terms; nullptr: nothing stored
  std::uint64_t key[6] = {};     ///< the bits of F_z, dpi, lambda*_mux, lambda'_mux, gamma, gamma*
  unsigned flags = 0;            ///< MF 5.2 form (bit 0), curvature limit (bit 1)
  MfLoadTerms terms{};
  /// The operating point after the input processing (clamps, F_z0', dfz, dpi, alpha*,
  /// gamma*, lambda*_mu), kept where neither MF's low-speed model nor LMUV is on: reused
  /// for the same bits of F_z, pressure, alpha, gamma, the LMUX factor and sgn(V_cx) (and
  /// the same options), with kappa and V_cx of the call; the load terms above are then
  /// those of this point. Opaque (tire/mf61.cpp's own struct).
  bool point_valid = false;
  std::uint64_t point_key[6] = {};
  unsigned point_flags = 0;
  alignas(double) unsigned char point[256] = {};
};
/// evaluate_longitudinal() with the caller's memo of the load terms (the same doubles).
MfLongitudinal evaluate_longitudinal(const TirFile& tire, const MfInput& in, const MfOptions& options, MfLoadMemo& memo);

}  // namespace tl::tire
