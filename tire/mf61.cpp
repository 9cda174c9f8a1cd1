#include "tractionlab/tire/mf61.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <cstddef>
#include <numbers>
#include <type_traits>

// Equation numbers: Pacejka, Tire and Vehicle Dynamics, 3rd ed. (2012), appendix to
// ch. 4 ("4.Ennn"), and Besselink, Schmeitz, Pacejka, "An improved Magic Formula /
// Swift tyre model that can handle inflation pressure changes", VSD 48 (2010)
// ("Annn"), where MFeval takes the paper's form. Each departure from the book is
// listed in docs/tire-mf61.md.

namespace tl::tire {
namespace {

constexpr double kEps = 1e-6;  // MFeval's epsilon for the denominators (book 4.E6a)
constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }  // sign(), 0 at 0
double sgn1(double x) { return x < 0.0 ? -1.0 : 1.0; }                  // sign() with sign(0) = 1 (the guards)
double sq(double x) { return x * x; }
// tan and sin, without the call at +-0 (Annex F: tan(+-0) and sin(+-0) are +-0, as returned
// here): the quarter car's slip angle and camber are 0.
double tan0(double x) { return x == 0.0 ? x : std::tan(x); }
double sin0(double x) { return x == 0.0 ? x : std::sin(x); }

bool is_mf5(MfVersion v) { return v == MfVersion::MF52 || v == MfVersion::PAC2002; }

// The operating point after MFeval's input processing (parseInputs, calculateBasic).
struct Point {
  double ufz = 0, ukappa = 0;  // unlimited load (>= 0) and slip
  double fz = 0, fz_low = 0;   // Fz <= FZMAX; and >= FZMIN (Dt, Dr, loaded radius)
  double kappa = 0, alpha = 0, gamma = 0, p = 0, vx = 0;
  bool flip_fy = false;  // F_y0 changes sign (V_cx < 0 with alpha*)
  bool low = false;  // |vx| <= VXLOW
  double red = 1;    // the smooth low-speed reduction factor
  double fz0p = 0, dfz = 0, dpi = 0;
  double astar = 0, gstar = 0, cos_aprime = 1;
  double lmux_star = 1, lmuy_star = 1, lmux_prime = 1, lmuy_prime = 1;
};

// with_mz false: without cos(alpha'), which only the aligning moment reads.
Point prepare(const TirFile& t, const MfInput& in, const MfOptions& o, double lmu_scale, bool with_mz = true) {
  const MfParams& p = t.p;
  Point s;
  s.vx = in.vx;
  s.ufz = in.fz > 0.0 ? in.fz : 0.0;
  s.ukappa = in.kappa;
  s.fz = s.fz_low = s.ufz;
  s.kappa = in.kappa;
  s.alpha = in.alpha;
  s.gamma = in.gamma;
  s.p = in.pressure != 0.0 ? in.pressure : p.INFLPRES;

  if (o.low_speed && p.VXLOW > 0.0) {
    if (std::abs(in.vx) <= p.VXLOW) {
      s.low = true;
      s.red = 1.0 - 0.5 * (1.0 + std::cos(kPi * (in.vx / p.VXLOW)));
      s.kappa *= std::abs(in.vx / p.VXLOW);
    }
    const double speed_sum = std::abs(in.vx) + std::abs(tan0(in.alpha) * in.vx);
    if (speed_sum < p.VXLOW) s.alpha *= speed_sum / p.VXLOW;
  }
  if (o.clamp_inputs) {
    s.alpha = std::clamp(s.alpha, p.ALPMIN, p.ALPMAX);
    s.gamma = std::clamp(s.gamma, p.CAMMIN, p.CAMMAX);
    s.fz = std::min(s.fz, p.FZMAX);
    s.fz_low = std::max(s.fz, p.FZMIN);
    s.p = std::clamp(s.p, p.PRESMIN, p.PRESMAX);
    s.kappa = std::clamp(s.kappa, p.KPUMIN, p.KPUMAX);
  }

  const double avx = std::abs(s.vx);
  const double vsx = -s.kappa * avx;             // 4.E5
  const double vsy = tan0(s.alpha) * avx;    // 2.12 (ISO: no minus sign)
  if (with_mz) {
    const double vc = std::sqrt(sq(s.vx) + sq(vsy));
    const double vc_prime = vc + kEps * sgn1(vc);  // 4.E6a
    s.cos_aprime = std::cos(std::acos(s.vx / vc_prime));  // 4.E6
  }

  s.fz0p = p.LFZO * p.FNOMIN;                                         // 4.E1
  s.dfz = (s.fz - s.fz0p) / s.fz0p;                                   // 4.E2a
  s.dpi = p.NOMPRES > 0.0 ? (s.p - p.NOMPRES) / p.NOMPRES : 0.0;      // 4.E2b
  s.astar = o.use_alpha_star ? tan0(s.alpha) * sgn(s.vx) : s.alpha;  // 4.E3
  s.gstar = o.use_alpha_star ? sin0(s.gamma) : s.gamma;              // 4.E4
  s.flip_fy = o.use_alpha_star && s.vx < 0.0;
  const double decay =
      (p.LMUV != 0.0 && p.LONGVL > 0.0) ? 1.0 + p.LMUV * std::sqrt(sq(vsx) + sq(vsy)) / p.LONGVL : 1.0;  // V_s: 4.E7
  s.lmux_star = p.LMUX * lmu_scale / decay;  // 4.E7
  s.lmuy_star = p.LMUY * lmu_scale / decay;
  s.lmux_prime = s.lmux_star;  // 4.E8 with A_mu = 1
  s.lmuy_prime = s.lmuy_star;
  return s;
}

struct Fy0Result {
  double fy0 = 0, muy = 0, kya = 0, shy = 0, svy = 0, by = 0, cy = 0, dy = 0, ey = 0, kyg0 = 0;
};

// Pure lateral force, 4.E19-4.E30, at the camber term gy (gamma* for MF 6.x,
// gamma* LGAY for MF 5.2).
Fy0Result pure_fy(const MfParams& p, bool mf5, const Point& s, double gy, bool limit) {
  Fy0Result r;
  const double fz = s.fz, dfz = s.dfz, dpi = s.dpi, fz0p = s.fz0p;
  r.kya = p.PKY1 * fz0p * (1.0 + p.PPY1 * dpi) * (1.0 - p.PKY3 * std::abs(gy)) *
          std::sin(p.PKY4 * std::atan((fz / fz0p) / ((p.PKY2 + p.PKY5 * sq(gy)) * (1.0 + p.PPY2 * dpi)))) *
          p.LKY;                                                                  // 4.E25
  const double svyg = fz * (p.PVY3 + p.PVY4 * dfz) * gy * p.LKYC * s.lmuy_prime;  // 4.E28
  if (mf5) {
    const double kya0 = p.PKY1 * fz0p * std::sin(p.PKY4 * std::atan(fz / (p.PKY2 * fz0p))) * p.LKYC;
    r.kyg0 = (p.PHY3 * kya0 + fz * (p.PVY3 + p.PVY4 * dfz)) * p.LKYC;  // MF 5.2 (MFeval)
    r.shy = (p.PHY1 + p.PHY2 * dfz) * p.LHY + p.PHY3 * gy * p.LKYC;     // MF 5.2
  } else {
    r.kyg0 = fz * (p.PKY6 + p.PKY7 * dfz) * (1.0 + p.PPY5 * dpi) * p.LKYC;                     // 4.E30
    r.shy = (p.PHY1 + p.PHY2 * dfz) * p.LHY + (r.kyg0 * gy - svyg) / (r.kya + kEps * sgn1(r.kya));  // 4.E27
  }
  r.svy = fz * (p.PVY1 + p.PVY2 * dfz) * p.LVY * s.lmuy_prime + svyg;  // 4.E29
  if (s.low) {
    r.svy *= s.red;
    r.shy *= s.red;
  }
  const double ay = s.astar + r.shy;  // 4.E20
  r.cy = p.PCY1 * p.LCY;              // 4.E21
  r.muy = (p.PDY1 + p.PDY2 * dfz) * (1.0 + p.PPY3 * dpi + p.PPY4 * sq(dpi)) * (1.0 - p.PDY3 * sq(gy)) *
          s.lmuy_star;  // 4.E23
  r.dy = r.muy * fz;    // 4.E22
  r.ey = (p.PEY1 + p.PEY2 * dfz) * (1.0 + p.PEY5 * sq(gy) - (p.PEY3 + p.PEY4 * gy) * sgn1(ay)) * p.LEY;  // 4.E24
  if (limit && r.ey > 1.0) r.ey = 1.0;
  r.by = r.kya / (r.cy * r.dy + kEps * sgn1(r.dy));  // 4.E26
  const double bay = r.by * ay;
  r.fy0 = r.dy * std::sin(r.cy * std::atan(bay - r.ey * (bay - std::atan(bay)))) + r.svy;  // 4.E19
  if (s.flip_fy) r.fy0 = -r.fy0;
  if (fz == 0.0) r.muy = 0.0;
  return r;
}

struct FyResult {
  double fy = 0, gyk = 1, svyk = 0;
};

// Combined lateral force, 4.E58-4.E67.
FyResult combined_fy(const MfParams& p, const Point& s, double gy, double fy0, double muy, bool limit) {
  FyResult r;
  const double dvyk = muy * s.fz * (p.RVY1 + p.RVY2 * s.dfz + p.RVY3 * gy) * std::cos(std::atan(p.RVY4 * s.astar));  // 4.E67
  r.svyk = dvyk * std::sin(p.RVY5 * std::atan(p.RVY6 * s.kappa)) * p.LVYKA;  // 4.E66
  const double shyk = p.RHY1 + p.RHY2 * s.dfz;                              // 4.E65
  double eyk = p.REY1 + p.REY2 * s.dfz;                                     // 4.E64
  if (limit && eyk > 1.0) eyk = 1.0;
  const double cyk = p.RCY1;                                                                   // 4.E63
  const double byk = (p.RBY1 + p.RBY4 * sq(gy)) * std::cos(std::atan(p.RBY2 * (s.astar - p.RBY3))) * p.LYKA;  // 4.E62
  const double ks = s.kappa + shyk;                                                            // 4.E61
  const double b0 = byk * shyk, b = byk * ks;
  const double gyk0 = std::cos(cyk * std::atan(b0 - eyk * (b0 - std::atan(b0))));  // 4.E60
  r.gyk = std::cos(cyk * std::atan(b - eyk * (b - std::atan(b)))) / gyk0;         // 4.E59
  if (s.low) r.svyk *= s.red;
  r.fy = r.gyk * fy0 + r.svyk;  // 4.E58
  return r;
}

struct Core {
  double fx = 0, fy = 0, mz = 0, mux = 0, muy = 0, kxk = 0, kya = 0, t = 0, mzr = 0;
  MfTerms terms;
};

void basic_terms(const Point& s, MfTerms& T) {
  T.fz = s.fz;
  T.kappa = s.kappa;
  T.alpha = s.alpha;
  T.gamma = s.gamma;
  T.pressure = s.p;
  T.dfz = s.dfz;
  T.dpi = s.dpi;
  T.alpha_star = s.astar;
  T.gamma_star = s.gstar;
  T.reduction = s.red;
}

// Longitudinal force, pure (4.E9-4.E18) and combined (4.E50-4.E57): what the quarter
// car needs (evaluate_longitudinal), and the first part of forces().
struct FxResult {
  double mux = 0, kxk = 0, fx = 0;
};

// Whether G_xa (4.E51) is exactly 1.0 without evaluating it. At alpha* = 0 (the quarter
// car; alpha* = +-0) b = B_xa (alpha* + S_Hxa) equals b0 = B_xa S_Hxa (signed zeros compare
// equal) unless both are NaN, so 4.E51 is G_xa0 / G_xa0, which is exactly 1.0 in IEEE
// arithmetic for a finite non-zero G_xa0. G_xa0 = cos(C_xa atan(t)) is never exactly 0
// (no double is an odd multiple of pi/2) and never infinite; it is NaN only if C_xa is
// not finite or t = b0 - E_xa (b0 - atan b0) is NaN, and t is not NaN where b0 and E_xa
// are finite (an overflow of E_xa (b0 - atan b0) gives -+inf, not NaN). b0 is finite where
// RBX2 kappa is not NaN (cos(atan(.)) is then in [0, 1]) and the bound
// |B_xa S_Hxa| <= (|RBX1 + RBX3 gamma*^2| |LXAL|) |S_Hxa| (rounding is monotone) is finite.
// Anywhere else the full expression runs, NaN included: the result is the same double.
bool gxa_is_one(const MfParams& p, const Point& s, double bxa_load, double cxa, double exa, double shxa) {
  return s.astar == 0.0 && !std::isnan(p.RBX2 * s.kappa) && std::isfinite(cxa) && std::isfinite(exa) &&
         std::isfinite(std::abs(bxa_load) * std::abs(p.LXAL) * std::abs(shxa));
}

// The terms longitudinal() writes: MfTerms for evaluate(), this for the quarter car's
// evaluate_longitudinal() (without zeroing the other 27 terms each call).
struct LonTerms {
  double fx0 = 0, cx = 0, dx = 0, bx = 0, ex = 0, shx = 0, svx = 0, gxa = 1;
};

// exp(x), remembering the last argument and result of this thread: exp(PKX3 dfz) sees
// the same F_z for many steps (a quarter car on its tire spring: two values of F_z in
// 4000 steps of the paper's manoeuvre). exp is a pure function: the same double.
double exp_memo(double x) {
  thread_local std::uint64_t last_bits = 0;  // the bits of +0.0
  thread_local double last = 1.0;            // exp(+0) = 1 exactly
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  if (bits != last_bits) {
    last = std::exp(x);
    last_bits = bits;
  }
  return last;
}

// load_terms()'s results: mu_x, C_x, D_x, K_xk, B_x, S_Hx and S_Vx before the low-speed
// reduction, E_x's load factor, E_xa, B_xa's camber factor.
struct MfLoadTerms {
  double mux, cx, dx, kxk, bx, shx, svx, ex_load, exa, bxa_load;  // no initialisers: a local is written whole
};

// The terms of longitudinal() that depend on the load, pressure, friction scaling and
// camber alone (not on the slip or the low-speed reduction), in its arithmetic.
// (Inlined: evaluate()'s car path calls it once per call and keeps its terms in registers.)
[[gnu::always_inline]] inline void load_terms(const MfParams& p, bool mf5, bool lim, const Point& s, MfLoadTerms& L) {
  const double fz = s.fz, dfz = s.dfz, dpi = s.dpi;
  // Pure longitudinal force, 4.E9-4.E18 (camber: gamma, not gamma*, as MFeval).
  const double gx = mf5 ? s.gamma * p.LGAX : s.gamma;
  L.cx = p.PCX1 * p.LCX;  // 4.E11
  double mux = (p.PDX1 + p.PDX2 * dfz) * (1.0 + p.PPX3 * dpi + p.PPX4 * sq(dpi)) * (1.0 - p.PDX3 * sq(gx)) *
               s.lmux_star;  // 4.E13
  if (fz == 0.0) mux = 0.0;
  L.mux = mux;
  L.dx = mux * fz;  // 4.E12
  L.kxk =
      fz * (p.PKX1 + p.PKX2 * dfz) * exp_memo(p.PKX3 * dfz) * (1.0 + p.PPX1 * dpi + p.PPX2 * sq(dpi)) * p.LKX;  // 4.E15
  L.bx = L.kxk / (L.cx * L.dx + kEps * sgn1(L.dx));  // 4.E16
  L.shx = (p.PHX1 + p.PHX2 * dfz) * p.LHX;           // 4.E17 (before the low-speed reduction)
  L.svx = fz * (p.PVX1 + p.PVX2 * dfz) * p.LVX * s.lmux_prime;  // 4.E18 (likewise)
  L.ex_load = p.PEX1 + p.PEX2 * dfz + p.PEX3 * sq(dfz);          // 4.E14's first factor
  double exa = p.REX1 + p.REX2 * dfz;  // 4.E56
  if (lim && exa > 1.0) exa = 1.0;
  L.exa = exa;
  L.bxa_load = p.RBX1 + p.RBX3 * sq(s.gstar);  // 4.E54's first factor
}

template <class Terms>
[[gnu::always_inline]] inline FxResult longitudinal(const MfParams& p, bool mf5, bool lim, const Point& s, Terms& T) {
  MfLoadTerms L;
  load_terms(p, mf5, lim, s, L);
  // Pure longitudinal force, 4.E9-4.E18 (the load terms: load_terms()).
  T.cx = L.cx;  // 4.E11
  const double mux = L.mux;  // 4.E13
  T.dx = L.dx;  // 4.E12
  const double kxk = L.kxk;  // 4.E15
  T.bx = L.bx;  // 4.E16
  T.shx = L.shx;  // 4.E17
  T.svx = L.svx;  // 4.E18
  if (s.low) {
    T.svx *= s.red;
    T.shx *= s.red;
  }
  const double kx = s.kappa + T.shx;  // 4.E10
  T.ex = L.ex_load * (1.0 - p.PEX4 * sgn(kx)) * p.LEX;  // 4.E14
  if (lim && T.ex > 1.0) T.ex = 1.0;
  const double bkx = T.bx * kx;
  T.fx0 = T.dx * std::sin(T.cx * std::atan(bkx - T.ex * (bkx - std::atan(bkx)))) + T.svx;  // 4.E9
  if (s.vx < 0.0) T.fx0 = -T.fx0;

  // Combined longitudinal force, 4.E50-4.E57.
  const double cxa = p.RCX1;  // 4.E55
  const double exa = L.exa;   // 4.E56
  const double shxa = p.RHX1;  // 4.E57
  const double bxa_load = L.bxa_load;
  if (gxa_is_one(p, s, bxa_load, cxa, exa, shxa)) {
    T.gxa = 1.0;  // G_xa0 / G_xa0 (see gxa_is_one)
  } else {
    const double bxa = bxa_load * std::cos(std::atan(p.RBX2 * s.kappa)) * p.LXAL;  // 4.E54
    const double as = s.astar + shxa;                                              // 4.E53
    const double b0 = bxa * shxa, b = bxa * as;
    const double gxa0 = std::cos(cxa * std::atan(b0 - exa * (b0 - std::atan(b0))));  // 4.E52
    // 4.E51; at alpha* = 0 b is b0 and the numerator is G_xa0 itself.
    T.gxa = (b == b0 ? gxa0 : std::cos(cxa * std::atan(b - exa * (b - std::atan(b))))) / gxa0;
  }
  const double fx = T.gxa * T.fx0;  // 4.E50

  return {mux, kxk, fx};
}

Core forces(const TirFile& tf, const Point& s, const MfOptions& o) {
  const MfParams& p = tf.p;
  const bool mf5 = is_mf5(tf.version);
  const bool lim = o.limit_curvature;
  Core c;
  MfTerms& T = c.terms;
  basic_terms(s, T);
  const double dfz = s.dfz, dpi = s.dpi;

  // Longitudinal force, pure and combined.
  const FxResult lon = longitudinal(p, mf5, lim, s, T);
  const double mux = lon.mux, kxk = lon.kxk;
  c.fx = lon.fx;

  // Pure lateral force with the camber, and at zero camber (for Mz).
  const double gy = mf5 ? s.gstar * p.LGAY : s.gstar;
  const Fy0Result y = pure_fy(p, mf5, s, gy, lim);
  const Fy0Result y0 = pure_fy(p, mf5, s, 0.0, lim);
  T.fy0 = y.fy0;
  T.cy = y.cy;
  T.dy = y.dy;
  T.by = y.by;
  T.ey = y.ey;
  T.shy = y.shy;
  T.svy = y.svy;
  T.kyg0 = y.kyg0;

  // Aligning moment terms, 4.E34-4.E47 (Bt, Dt: A58, A60).
  const double gz = mf5 ? s.gamma * p.LGAZ : s.gamma;    // where MFeval takes gamma
  const double gzs = mf5 ? s.gstar * p.LGAZ : s.gstar;   // where it takes gamma*
  double fzm = o.clamp_inputs ? s.fz_low : s.fz;
  if (o.clamp_inputs && s.fz <= 0.0) fzm = 0.0;
  const double R0 = p.UNLOADED_RADIUS;
  const double sht = p.QHZ1 + p.QHZ2 * dfz + (p.QHZ3 + p.QHZ4 * dfz) * gzs;  // 4.E35
  const double kya_p = y.kya + kEps * sgn1(y.kya);                         // 4.E39
  const double shf = y.shy + y.svy / kya_p;                                // 4.E38
  const double ar = s.astar + shf;                                         // 4.E37
  const double at = s.astar + sht;                                         // 4.E34
  T.dt = (p.QDZ1 + p.QDZ2 * dfz) * (1.0 - p.PPZ1 * dpi) * (1.0 + p.QDZ3 * gz + p.QDZ4 * sq(gz)) * fzm *
         (R0 / s.fz0p) * p.LTR;                                                                              // A60
  T.bt = (p.QBZ1 + p.QBZ2 * dfz + p.QBZ3 * sq(dfz)) * (1.0 + p.QBZ4 * gz + p.QBZ5 * std::abs(gz)) * p.LKY /
         s.lmuy_star;                                                                                        // A58
  T.ct = p.QCZ1;                                                                                             // 4.E41
  T.et = (p.QEZ1 + p.QEZ2 * dfz + p.QEZ3 * sq(dfz)) * (1.0 + (p.QEZ4 + p.QEZ5 * gzs) * (2.0 / kPi) * std::atan(T.bt * T.ct * at));  // 4.E44
  if (lim && T.et > 1.0) T.et = 1.0;
  T.dr = fzm * R0 *
         ((p.QDZ6 + p.QDZ7 * dfz) * p.LRES +
          ((p.QDZ8 + p.QDZ9 * dfz) * (1.0 + p.PPZ2 * dpi) + (p.QDZ10 + p.QDZ11 * dfz) * std::abs(gzs)) * gzs * p.LKZC) *
         s.lmuy_star * sgn(s.vx) * std::cos(s.astar);                 // 4.E47
  T.br = p.QBZ9 * p.LKY / s.lmuy_star + p.QBZ10 * y.by * y.cy;       // 4.E45
  const double cr = 1.0;                                             // 4.E46 (no turn slip)

  // Combined lateral force.
  const FyResult fy = combined_fy(p, s, gy, y.fy0, y.muy, lim);
  c.fy = fy.fy;
  T.gyk = fy.gyk;
  T.svyk = fy.svyk;

  // Combined aligning moment, 4.E71-4.E75 (alpha_eq: A54, A55; s: A56).
  const double kr = sq(kxk / kya_p) * sq(s.kappa);
  const double ar_eq = std::atan(std::sqrt(sq(std::tan(ar)) + kr)) * sgn(ar);  // A54
  const double at_eq = std::atan(std::sqrt(sq(std::tan(at)) + kr)) * sgn(at);  // A55
  const double arm = R0 * (p.SSZ1 + p.SSZ2 * (c.fy / p.FNOMIN) + (p.SSZ3 + p.SSZ4 * dfz) * gz) * p.LS;  // A56
  double mzr = T.dr * std::cos(cr * std::atan(T.br * ar_eq));  // 4.E75
  // F_y' (4.E74): F_y0 at zero camber times G_yk with the camber kept (MFeval), which
  // is the G_yk above (it depends on neither F_y0 nor mu_y).
  T.fy_prime = fy.gyk * y0.fy0;
  const double bat = T.bt * at_eq;
  double t = T.dt * std::cos(T.ct * std::atan(bat - T.et * (bat - std::atan(bat)))) * s.cos_aprime;  // 4.E73
  t *= p.LFZO;  // MFeval (as TNO's solver)
  if (s.low) {
    t *= s.red;
    mzr *= s.red;
  }
  if (mf5)  // MF 5.2, with S_Vyk of the zero-camber mu_y (MFeval)
    c.mz = -t * (c.fy - combined_fy(p, s, gy, y0.fy0, y0.muy, lim).svyk) + mzr + arm * c.fx;
  else
    c.mz = -t * T.fy_prime + mzr + arm * c.fx;  // 4.E71, 4.E72

  c.mux = mux;
  c.muy = y.muy;
  c.kxk = kxk;
  c.kya = y.kya;
  c.t = t;
  c.mzr = mzr;
  return c;
}

// Overturning moment: the TNO / Besselink draft form (49) that MFeval uses.
double overturning(const TirFile& tf, const Point& s, double fy) {
  const MfParams& p = tf.p;
  double fz = s.fz;
  if (p.FZMIN > 0.0 && fz < p.FZMIN) fz *= sq(fz / p.FZMIN);  // MFeval's low-load reduction
  const double g = s.gamma, fz0 = p.FNOMIN, R0 = p.UNLOADED_RADIUS;
  return R0 * fz * p.LMX *
             (p.QSX1 * p.LVMX - p.QSX2 * g * (1.0 + p.PPMX1 * s.dpi) - p.QSX12 * g * std::abs(g) + p.QSX3 * fy / fz0 +
              p.QSX4 * std::cos(p.QSX5 * std::atan(sq(p.QSX6 * fz / fz0))) *
                  std::sin(p.QSX7 * g + p.QSX8 * std::atan(p.QSX9 * fy / fz0)) +
              p.QSX10 * std::atan(p.QSX11 * fz / fz0) * g) +
         R0 * fy * p.LMX * (p.QSX13 + p.QSX14 * std::abs(g));
}

// Rolling resistance moment: A48 (MF 6.x) or the MF-Tyre 5.2 form, as MFeval.
double rolling(const TirFile& tf, const Point& s, double fx, bool low_speed) {
  const MfParams& p = tf.p;
  const double vx = s.vx;
  if (vx == 0.0) return 0.0;
  double fz = s.ufz;
  if (p.FZMIN > 0.0 && fz < p.FZMIN) fz *= fz / p.FZMIN;  // MFeval's low-load reduction
  const double fz0 = p.FNOMIN, R0 = p.UNLOADED_RADIUS;
  const double vr = p.LONGVL > 0.0 ? vx / p.LONGVL : 0.0;
  const double vr4 = sq(sq(vr));
  double my = 0.0;
  if (is_mf5(tf.version)) {
    my = -R0 * fz * p.LMY * (p.QSY1 + p.QSY2 * (fx / fz0) + p.QSY3 * std::abs(vr) + p.QSY4 * vr4);
  } else {
    const double pr = p.NOMPRES > 0.0 ? std::pow(s.p / p.NOMPRES, p.QSY8) : 1.0;
    my = -R0 * fz0 * p.LMY *
         (p.QSY1 + p.QSY2 * (fx / fz0) + p.QSY3 * std::abs(vr) + p.QSY4 * vr4 +
          (p.QSY5 + p.QSY6 * (fz / fz0)) * sq(s.gamma)) *
         (std::pow(fz / fz0, p.QSY7) * pr);
  }
  if (vx < 0.0) my = -my;
  if (low_speed && p.VXLOW > 0.0) {
    // MFeval's low-speed interpolation (in kappa, between locked and VXLOW / |vx| - 1).
    const double hi = p.VXLOW / std::abs(vx) - 1.0;
    const double lo = -1.0 - p.VXLOW - hi;
    const double k = s.ukappa;
    if (k >= lo && k <= hi)
      my *= std::sin((0.5 * kPi) * (k + 1.0) / (hi + 1.0));
    else if (k < lo)
      my = -my;
  }
  return my;
}

// Effective rolling radius (A3, A7 of the paper as MFeval), loaded radius and deflection.
void radii(const TirFile& tf, const MfInput& in, const Point& s, double fx, double fy, MfOutput& out) {
  const MfParams& p = tf.p;
  const double R0 = p.UNLOADED_RADIUS, V0 = p.LONGVL, fz0 = p.FNOMIN;
  const double cz = p.VERTICAL_STIFFNESS * (1.0 + p.PFZ1 * s.dpi);
  const auto r_omega = [&](double w) {
    const double x = V0 > 0.0 ? w * R0 / V0 : 0.0;
    return R0 * (p.Q_RE0 + p.Q_V1 * sq(x));
  };
  const bool vertical = cz > 0.0;
  const double drop =
      vertical ? (fz0 / cz) * (p.DREFF * std::atan(p.BREFF * (s.ufz / fz0)) + p.FREFF * (s.ufz / fz0)) : 0.0;
  double w = in.omega, rw = 0.0, re = 0.0;
  if (w != 0.0) {
    rw = r_omega(w);
    re = rw - drop;
  } else {
    // Fixed-point iteration of MFeval's calculateRe (omega from vx, kappa and Re).
    double re_old = R0;
    re = 0.965 * R0;
    for (int i = 0; i < 100 && std::abs(re_old - re) > 1e-9 && re != 0.0; ++i) {
      re_old = re;
      w = (s.ukappa * s.vx + s.vx) / re;
      rw = r_omega(w);
      re = rw - drop;
    }
  }
  out.omega = w;
  if (!vertical) {
    out.effective_radius = out.loaded_radius = out.deflection = kNaN;
    return;
  }
  out.effective_radius = re;

  const double cz0 = p.VERTICAL_STIFFNESS;
  const double qfz1 = std::sqrt(std::max(sq(cz0 * R0 / fz0) - 4.0 * p.Q_FZ2, 0.0));
  const double vterm = V0 > 0.0 ? p.Q_V2 * (R0 / V0) * std::abs(w) : 0.0;
  if (tf.version != MfVersion::MF62) {
    // MF 5.2 / 6.1: Fz = (Q_FZ1 x + Q_FZ2 x^2) ext, x = rho / R0 (A3.3), solved for x.
    const double ext = (1.0 + vterm - sq(p.Q_FCX * fx / fz0) - sq(p.Q_FCY * fy / fz0)) * (1.0 + p.PFZ1 * s.dpi) * fz0;
    const double load = s.fz_low;
    double x = kNaN;
    if (ext > 0.0) {
      const double c = load / ext;
      const double den = qfz1 + std::sqrt(sq(qfz1) + 4.0 * p.Q_FZ2 * c);
      x = den > 0.0 ? 2.0 * c / den : kNaN;  // the positive root, without cancellation
    }
    const double rho = std::max(x * R0, 0.0);
    out.deflection = std::isnan(x) ? kNaN : rho;
    out.loaded_radius = std::isnan(x) ? kNaN : std::max(rw - rho, 0.0);
    return;
  }
  // MF 6.2: Fz(Rl) of the MF-Tyre/MF-Swift 6.2 equation manual, solved for Rl.
  const double g = s.gamma;
  const double rtw = (1.075 - 0.5 * p.ASPECT_RATIO) * p.WIDTH;
  const auto fz62 = [&](double rl, double& rho_z) {
    const double q = rw != 0.0 ? rl / rw : 0.0;
    const double sfyg = (p.Q_FYS1 + p.Q_FYS2 * q + p.Q_FYS3 * sq(q)) * g;
    const double rho_fr = std::max(rw - rl, 0.0);
    const double den = (p.Q_CAM1 * rw + p.Q_CAM2 * sq(rw)) * g;
    double rho_g = 0.0;
    if (den != 0.0) rho_g = sq((p.Q_CAM1 * rl + p.Q_CAM2 * sq(rl)) * g / den) * (rtw / 8.0) * std::abs(std::tan(g));
    rho_g -= p.Q_CAM3 * rho_fr * std::abs(g);
    if (std::isnan(rho_g)) rho_g = 0.0;
    rho_z = std::max(rho_fr + rho_g, 0.0);
    const double x = rho_z / R0;
    const double fcorr = (1.0 + vterm - sq(p.Q_FCX * fx / fz0) -
                          sq(std::pow(x, p.Q_FCY2) * (p.Q_FCY * (fy - sfyg) / fz0))) *
                         (1.0 + p.PFZ1 * s.dpi);
    return fcorr * (qfz1 * x + p.Q_FZ2 * sq(x)) * fz0;
  };
  const double target = s.fz;
  double rho = 0.0;
  double lo = 0.0, hi = rw;  // Fz falls as Rl rises
  if (!(rw > 0.0) || !(fz62(lo, rho) >= target)) {
    out.loaded_radius = out.deflection = kNaN;
    return;
  }
  if (fz62(hi, rho) >= target) {  // the camber deflection alone carries the load
    out.loaded_radius = hi;
    out.deflection = rho;
    return;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * rw; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fz62(mid, rho) >= target ? lo : hi) = mid;
  }
  out.loaded_radius = 0.5 * (lo + hi);
  fz62(out.loaded_radius, rho);
  out.deflection = rho;
}

// How the road friction r = mu / mu0 enters (o.friction): the MF's LMUX/LMUY scaled
// by r (lmu), or the curve scaled by r (scale) at the input (linear similarity) or at
// the input stretched by 1/r in slip (Pacejka similarity). One place for evaluate() and
// evaluate_longitudinal(), so the two stay the same doubles.
struct FrictionEntry {
  MfInput stretched;
  double lmu = 1.0, scale = 1.0;
};
FrictionEntry friction_entry(const MfInput& in, const MfOptions& o, double r) {
  FrictionEntry f{in};
  switch (o.friction) {
    case RoadFriction::ScalingFactors:
      f.lmu = r;
      break;
    case RoadFriction::SimilarityLinear:
      f.scale = r;
      break;
    case RoadFriction::SimilarityPacejka:
      f.scale = r;
      f.stretched.kappa = in.kappa / r;
      f.stretched.alpha = std::atan(std::tan(in.alpha) / r);
      break;
  }
  return f;
}

}  // namespace

MfOutput evaluate(const TirFile& tire, const MfInput& in, const MfOptions& o) {
  MfOutput out;
  const double r = o.mu_ratio;
  const bool friction = r > 0.0 && std::isfinite(r);
  const FrictionEntry fe = friction_entry(in, o, r);
  const MfInput& stretched = fe.stretched;
  const double lmu = fe.lmu, scale = fe.scale;
  const Point s = prepare(tire, in, o, 1.0);
  if (friction) {
    Point sf = s;
    if (o.friction == RoadFriction::ScalingFactors && r != 1.0) sf = prepare(tire, in, o, lmu);
    if (o.friction == RoadFriction::SimilarityPacejka) sf = prepare(tire, stretched, o, 1.0);
    const Core c = forces(tire, sf, o);
    out.fx = scale * c.fx;
    out.fy = scale * c.fy;
    out.mz = scale * c.mz;
    out.mux = scale * c.mux;
    out.muy = scale * c.muy;
    const double kscale = o.friction == RoadFriction::SimilarityLinear ? r : 1.0;
    out.kxk = kscale * c.kxk;
    out.kya = kscale * c.kya;
    out.t = c.t;
    out.mzr = scale * c.mzr;
    out.terms = c.terms;
  } else {
    basic_terms(s, out.terms);
  }
  out.fz = s.fz;
  out.mx = overturning(tire, s, out.fy);
  out.my = rolling(tire, s, out.fx, o.low_speed);
  radii(tire, in, s, out.fx, out.fy, out);
  return out;
}

namespace {
MfLongitudinal longitudinal_only(const TirFile& tire, const MfInput& in, const MfOptions& o) {
  // evaluate()'s path to fx, mux and kxk, term for term (the same doubles).
  MfLongitudinal out;
  const double r = o.mu_ratio;
  if (!(r > 0.0 && std::isfinite(r))) return out;
  const FrictionEntry fe = friction_entry(in, o, r);
  // lmu is 1 but with ScalingFactors; SimilarityPacejka evaluates at the stretched input.
  const MfInput& pin = o.friction == RoadFriction::SimilarityPacejka ? fe.stretched : in;
  const bool mf5 = is_mf5(tire.version), lim = o.limit_curvature;
  LonTerms T;
  const Point sf = prepare(tire, pin, o, fe.lmu, false);
  const FxResult lon = longitudinal(tire.p, mf5, lim, sf, T);
  out.fx = fe.scale * lon.fx;
  out.mux = fe.scale * lon.mux;
  out.kxk = (o.friction == RoadFriction::SimilarityLinear ? r : 1.0) * lon.kxk;
  return out;
}

// Fills the memo for `in` and `o` (the key of mf61_detail::matches()): the terms of
// longitudinal_only() that read neither kappa nor V_cx but through its sign, computed as
// there; from_memo() is the rest of it.
void fill_memo(const TirFile& tire, const MfInput& in, const MfOptions& o, MfLoadMemo& m) {
  const MfParams& p = tire.p;
  m = MfLoadMemo{};
  m.tire = &tire;
  m.key[0] = mf61_detail::bits(in.fz);
  m.key[1] = mf61_detail::bits(in.pressure);
  m.key[2] = mf61_detail::bits(in.alpha);
  m.key[3] = mf61_detail::bits(in.gamma);
  std::memcpy(&m.key[4], &o, 2 * sizeof(std::uint64_t));  // the flags and the method; mu_ratio
  m.vx_sign = mf61_detail::sign(in.vx);
  const bool fast = !(o.low_speed && p.VXLOW > 0.0) && !(p.LMUV != 0.0 && p.LONGVL > 0.0);
  const double r = o.mu_ratio;
  m.hot = fast && r > 0.0 && std::isfinite(r);  // else longitudinal_only() (no force without friction)
  if (!m.hot) return;
  const FrictionEntry fe = friction_entry(in, o, r);
  const MfInput& pin = o.friction == RoadFriction::SimilarityPacejka ? fe.stretched : in;
  const bool mf5 = is_mf5(tire.version), lim = o.limit_curvature;
  // prepare() reads kappa only for Point::kappa (clamped) and ::ukappa, V_cx only for
  // ::vx and through its sign (alpha*, flip_fy); on this path s.low is false.
  const Point s = prepare(tire, pin, o, fe.lmu, false);
  MfLoadTerms L;
  load_terms(p, mf5, lim, s, L);
  m.r = r;
  m.stretch = o.friction == RoadFriction::SimilarityPacejka;
  m.flip = s.vx < 0.0;
  m.kappa_lo = o.clamp_inputs ? p.KPUMIN : -std::numeric_limits<double>::infinity();
  m.kappa_hi = o.clamp_inputs ? p.KPUMAX : std::numeric_limits<double>::infinity();
  m.cx = L.cx;
  m.dx = L.dx;
  m.bx = L.bx;
  m.shx = L.shx;
  m.svx = L.svx;
  const double sgn_of[3] = {-1.0, 0.0, 1.0};  // sgn(kx), kx = kappa + S_Hx
  for (int i = 0; i < 3; ++i) {
    double ex = L.ex_load * (1.0 - p.PEX4 * sgn_of[i]) * p.LEX;  // 4.E14
    if (lim && ex > 1.0) ex = 1.0;
    m.ex[i] = ex;
  }
  m.exa = L.exa;
  m.bxa_load = L.bxa_load;
  m.astar = s.astar;
  m.gxa_one = s.astar == 0.0 && std::isfinite(p.RCX1) && std::isfinite(L.exa) &&
              std::isfinite(std::abs(L.bxa_load) * std::abs(p.LXAL) * std::abs(p.RHX1));  // gxa_is_one but kappa's part
  m.scale = fe.scale;
  m.mux_out = fe.scale * L.mux;
  m.kxk_out = (o.friction == RoadFriction::SimilarityLinear ? r : 1.0) * L.kxk;
}
}  // namespace

MfLongitudinal evaluate_longitudinal(const TirFile& tire, const MfInput& in, const MfOptions& o) {
  return longitudinal_only(tire, in, o);
}

MfLongitudinal mf61_detail::evaluate_longitudinal_refill(const TirFile& tire, const MfInput& in, const MfOptions& o,
                                                         MfLoadMemo& m) {
  if (!matches(tire, in, o, m)) fill_memo(tire, in, o, m);
  if (!m.hot) return longitudinal_only(tire, in, o);
  return from_memo(tire.p, m, in.kappa);
}

}  // namespace tl::tire
