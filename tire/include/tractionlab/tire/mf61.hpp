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

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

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

/// The caller's memo of evaluate_longitudinal() (the quarter car: one tire evaluated each
/// step at a load that seldom changes). Where neither MF's low-speed model (options
/// low_speed with VXLOW > 0) nor LMUV runs, every term of F_x, mu_x and K_xk but the slip's
/// is a function of the tire, F_z, the pressure, alpha, gamma, the options (mu_ratio
/// included) and sgn(V_cx) alone: the memo keeps those terms (after the input processing:
/// clamps, F_z0', dfz, dpi, alpha*, gamma*, lambda*_mu; then mu_x, C_x, D_x, K_xk, B_x,
/// S_Hx, S_Vx, E_x for each sign of kappa + S_Hx, E_xa, B_xa's camber factor, whether
/// G_xa = 1 at alpha* = 0, the road-friction scale), keyed by the bits of these inputs and
/// the address of the TirFile (which must not change in place while a memo refers to it).
/// A call with the same key evaluates only the slip's part, in the same arithmetic: the
/// result is the same doubles as without the memo. Elsewhere (the low-speed model or
/// LMUV on) the memo is not used. Empty when default-constructed; opaque to the caller.
struct MfLoadMemo {
  const void* tire = nullptr;       ///< the TirFile of the stored terms; nullptr: nothing stored
  std::uint64_t key[6] = {};        ///< the bits of F_z, pressure, alpha, gamma, the options' flags, mu_ratio
  int vx_sign = 0;                  ///< sgn(V_cx) (0 for 0 and NaN)
  /// The slip's part alone: the point is memoised (neither the low-speed model nor LMUV)
  /// and mu_ratio > 0 and finite (else evaluate_longitudinal() without the memo).
  bool hot = false;
  bool stretch = false;             ///< SimilarityPacejka: kappa / mu_ratio
  bool flip = false;                ///< V_cx < 0: F_x0 changes sign
  bool gxa_one = false;             ///< G_xa = 1 wherever RBX2 kappa is not NaN (alpha* = 0, finite bounds)
  double r = 1.0;                   ///< mu_ratio
  double kappa_lo = 0.0, kappa_hi = 0.0;  ///< KPUMIN, KPUMAX (-+inf without the clamp)
  double cx = 0.0, dx = 0.0, bx = 0.0, shx = 0.0, svx = 0.0;
  double ex[3] = {};                ///< E_x (limited) for sgn(kappa + S_Hx) = -1, 0 (or NaN), +1
  double exa = 0.0, bxa_load = 0.0, astar = 0.0;
  double scale = 1.0;               ///< the road-friction scale of F_x
  double mux_out = 0.0, kxk_out = 0.0;  ///< the results mu_x and K_xk
};

namespace mf61_detail {
// The memo's key of the options: their four flags and the friction method (8 bytes, no
// padding), then mu_ratio.
static_assert(sizeof(MfOptions) == 16 && offsetof(MfOptions, friction) == 4 && offsetof(MfOptions, mu_ratio) == 8 &&
              sizeof(RoadFriction) == 4 && std::is_trivially_copyable_v<MfOptions>);
inline std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
inline int sign(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }
/// Whether `m` holds the terms of these inputs.
inline bool matches(const TirFile& tire, const MfInput& in, const MfOptions& o, const MfLoadMemo& m) {
  std::uint64_t ob[2];
  std::memcpy(ob, &o, sizeof ob);
  return m.tire == &tire &&
         ((bits(in.fz) ^ m.key[0]) | (bits(in.pressure) ^ m.key[1]) | (bits(in.alpha) ^ m.key[2]) |
          (bits(in.gamma) ^ m.key[3]) | (ob[0] ^ m.key[4]) | (ob[1] ^ m.key[5])) == 0 &&
         sign(in.vx) == m.vx_sign;
}
/// The slip's part of evaluate_longitudinal() from a memo with `hot` set:
/// 4.E10, 4.E9, 4.E50-4.E54 in tire/mf61.cpp's arithmetic (the same doubles).
inline MfLongitudinal from_memo(const MfParams& p, const MfLoadMemo& m, double kappa_in) {
  const double kappa = std::clamp(m.stretch ? kappa_in / m.r : kappa_in, m.kappa_lo, m.kappa_hi);
  const double kx = kappa + m.shx;                            // 4.E10
  const double ex = m.ex[kx > 0.0 ? 2 : (kx < 0.0 ? 0 : 1)];  // 4.E14
  const double bkx = m.bx * kx;
  double fx0 = m.dx * std::sin(m.cx * std::atan(bkx - ex * (bkx - std::atan(bkx)))) + m.svx;  // 4.E9
  if (m.flip) fx0 = -fx0;
  double gxa = 1.0;  // G_xa0 / G_xa0 (tire/mf61.cpp, gxa_is_one)
  if (!(m.gxa_one && !std::isnan(p.RBX2 * kappa))) {
    const double cxa = p.RCX1, shxa = p.RHX1, exa = m.exa;
    const double bxa = m.bxa_load * std::cos(std::atan(p.RBX2 * kappa)) * p.LXAL;  // 4.E54
    const double as = m.astar + shxa;                                              // 4.E53
    const double b0 = bxa * shxa, b = bxa * as;
    const double gxa0 = std::cos(cxa * std::atan(b0 - exa * (b0 - std::atan(b0))));            // 4.E52
    gxa = (b == b0 ? gxa0 : std::cos(cxa * std::atan(b - exa * (b - std::atan(b))))) / gxa0;  // 4.E51
  }
  return {m.scale * (gxa * fx0), m.mux_out, m.kxk_out};  // 4.E50
}
/// A call whose inputs `m` does not hold (or off the memoised path): tire/mf61.cpp.
MfLongitudinal evaluate_longitudinal_refill(const TirFile& tire, const MfInput& in, const MfOptions& o, MfLoadMemo& m);
}  // namespace mf61_detail

/// evaluate_longitudinal() with the caller's memo of the load terms (the same doubles).
/// Inline: a call with the memo's inputs compares the key and evaluates the slip's part.
inline MfLongitudinal evaluate_longitudinal(const TirFile& tire, const MfInput& in, const MfOptions& options,
                                            MfLoadMemo& memo) {
  if (!mf61_detail::matches(tire, in, options, memo) || !memo.hot)
    return mf61_detail::evaluate_longitudinal_refill(tire, in, options, memo);
  return mf61_detail::from_memo(tire.p, memo, in.kappa);
}

}  // namespace tl::tire
