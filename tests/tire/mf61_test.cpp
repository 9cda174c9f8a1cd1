// The Magic Formula 6.1 evaluator (tire/mf61.hpp): against an independent Python
// implementation (tests/tire/mf61_reference.py) and against identities of the
// equations (docs/tire-mf61.md).
#include "tractionlab/tire/mf61.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "../src/python_ref.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <bit>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

// A double's bits, for the bit-for-bit comparisons.
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

using tl::tire::evaluate;
using tl::tire::MfInput;
using tl::tire::MfOptions;
using tl::tire::MfOutput;
using tl::tire::MfVersion;
using tl::tire::parse_tir;
using tl::tire::RoadFriction;
using tl::tire::TirFile;

const std::string kData = std::string(TL_SOURCE_DIR) + "/tests/tire/data/MagicFormula61_Parameters.tir";
const std::string kReference = std::string(TL_SOURCE_DIR) + "/tests/tire/mf61_reference.py";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The text of a .tir file with KEY's value replaced by `value` (KEY must be there).
std::string with_value(std::string text, const std::string& key, const std::string& value) {
  std::size_t pos = 0;
  while ((pos = text.find(key, pos)) != std::string::npos) {
    const bool line_start = pos == 0 || text[pos - 1] == '\n';
    const std::size_t eq = text.find('=', pos);
    const bool whole = eq != std::string::npos && text.find_first_not_of(' ', pos + key.size()) == eq;
    if (line_start && whole) {
      const std::size_t end = text.find_first_of("$\n", eq);
      text.replace(eq + 1, end - eq - 1, " " + value + " ");
      return text;
    }
    pos += key.size();
  }
  ADD_FAILURE() << "no key " << key;
  return text;
}

// The text with `line` added after the header [section].
std::string with_line(std::string text, const std::string& section, const std::string& line) {
  const std::size_t at = text.find("[" + section + "]");
  EXPECT_NE(at, std::string::npos) << section;
  const std::size_t nl = text.find('\n', at);
  text.insert(nl + 1, line + "\n");
  return text;
}

const TirFile& sample() {
  static const TirFile t = tl::tire::read_tir(kData);
  return t;
}

MfOptions no_limits() {
  MfOptions o;
  o.low_speed = o.clamp_inputs = o.limit_curvature = false;
  return o;
}

// ---------------------------------------------------------------------------------
// Against the Python reference
// ---------------------------------------------------------------------------------

struct Point {
  MfInput in;
  bool low_speed, clamp, limit;
};

// Deterministic points: several hundred over Fz 0.2..1.8 FNOMIN, |kappa|, |alpha|,
// |gamma| <= 0.1, pressure NOMPRES +-20 %, and pure sweeps to |kappa| 0.5, |alpha| 0.3.
std::vector<MfInput> operating_points(const TirFile& t, double vx) {
  std::vector<MfInput> pts;
  std::uint64_t s = 0x2545F4914F6CDD1Dull;
  const auto u = [&] {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  const double fz0 = t.p.FNOMIN, p0 = t.p.NOMPRES;
  for (int i = 0; i < 400; ++i) {
    MfInput in;
    in.fz = fz0 * (0.2 + 1.6 * u());
    in.kappa = -0.1 + 0.2 * u();
    in.alpha = -0.1 + 0.2 * u();
    in.gamma = -0.1 + 0.2 * u();
    in.pressure = p0 * (0.8 + 0.4 * u());
    in.vx = vx;
    pts.push_back(in);
  }
  for (double load : {0.5, 1.0, 1.5}) {
    for (int i = -50; i <= 50; ++i) pts.push_back({load * fz0, 0.01 * i, 0.0, 0.0, vx, 0.0, 0.0});
    for (int i = -30; i <= 30; ++i) pts.push_back({load * fz0, 0.0, 0.01 * i, 0.0, vx, 0.0, 0.0});
  }
  return pts;
}

using tl::test::have_python;

struct RefResult {
  int status = -1;
  std::string line;
  double fx = 1, fy = 1, mz = 1, mx = 1, my = 1;
};

// Writes the tyre and the C++ results to files and runs the Python reference on them.
RefResult run_reference(const std::string& name, const std::string& tir_text, const std::vector<Point>& points) {
  const std::string dir = testing::TempDir();
  const std::string tir = dir + "tl_mf61_" + std::to_string(getpid()) + "_" + name + ".tir";
  const std::string csv = dir + "tl_mf61_" + std::to_string(getpid()) + "_" + name + ".csv";
  std::ofstream(tir, std::ios::binary) << tir_text;
  const TirFile t = parse_tir(tir_text, tir);
  {
    std::ofstream out(csv);
    out << "fz,kappa,alpha,gamma,vx,pressure,low_speed,clamp,limit,fx,fy,mz,mx,my\n";
    char buf[512];
    for (const Point& pt : points) {
      MfOptions o;
      o.low_speed = pt.low_speed;
      o.clamp_inputs = pt.clamp;
      o.limit_curvature = pt.limit;
      const MfOutput r = evaluate(t, pt.in, o);
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                    pt.in.fz, pt.in.kappa, pt.in.alpha, pt.in.gamma, pt.in.vx, pt.in.pressure, pt.low_speed ? 1 : 0,
                    pt.clamp ? 1 : 0, pt.limit ? 1 : 0, r.fx, r.fy, r.mz, r.mx, r.my);
      out << buf;
    }
  }
  RefResult res;
  const tl::test::PythonRun ref = tl::test::run_python(kReference, tir, csv);
  res.status = ref.status;
  res.line = ref.output;
  const std::string& all = ref.output;
  const std::size_t at = all.find("max_rel ");
  if (at != std::string::npos) {
    std::sscanf(all.c_str() + at, "max_rel fx=%lf fy=%lf mz=%lf mx=%lf my=%lf", &res.fx, &res.fy, &res.mz, &res.mx,
                &res.my);
  }
  std::remove(tir.c_str());
  std::remove(csv.c_str());
  return res;
}

void expect_agreement(const std::string& name, const std::string& text, const std::vector<Point>& points) {
  const RefResult r = run_reference(name, text, points);
  std::cout << "[ mf61 vs Python ] " << name << ": " << r.line;
  EXPECT_EQ(r.status, 0) << r.line;  // the bounds: F 1e-6, M_z 1e-4 of peak
  // With margin: the two implementations agree to rounding.
  EXPECT_LT(r.fx, 1e-10) << r.line;
  EXPECT_LT(r.fy, 1e-10) << r.line;
  EXPECT_LT(r.mz, 1e-10) << r.line;
  EXPECT_LT(r.mx, 1e-10) << r.line;
  EXPECT_LT(r.my, 1e-10) << r.line;
}

std::vector<Point> with_flags(const std::vector<MfInput>& in, bool limits) {
  std::vector<Point> pts;
  for (const MfInput& i : in) pts.push_back({i, limits, limits, limits});
  return pts;
}

class Mf61Reference : public testing::Test {
 protected:
  void SetUp() override {
    if (!have_python()) GTEST_SKIP() << "python3 not found: the reference check is skipped";
  }
};

TEST_F(Mf61Reference, SampleTyreWithAndWithoutLimits) {
  const std::string text = slurp(kData);
  auto pts = operating_points(sample(), 16.6);
  auto fast = operating_points(sample(), 27.0);
  pts.insert(pts.end(), fast.begin(), fast.end());
  EXPECT_GT(pts.size(), 1000u);
  expect_agreement("limits", text, with_flags(pts, true));
  expect_agreement("no_limits", text, with_flags(pts, false));
}

TEST_F(Mf61Reference, EveryScalingFactorAndLmuv) {
  std::string text = slurp(kData);
  const std::vector<std::pair<std::string, std::string>> scale = {
      {"LFZO", "1.1"}, {"LCX", "1.05"}, {"LMUX", "0.9"},  {"LEX", "0.8"},  {"LKX", "1.2"},   {"LHX", "1.3"},
      {"LVX", "0.7"},  {"LCY", "0.95"}, {"LMUY", "0.85"}, {"LEY", "1.1"},  {"LKY", "0.9"},   {"LHY", "1.4"},
      {"LVY", "0.6"},  {"LTR", "1.15"}, {"LRES", "0.8"},  {"LXAL", "1.2"}, {"LYKA", "0.85"}, {"LVYKA", "1.3"},
      {"LS", "0.9"},   {"LKYC", "0.7"}, {"LKZC", "1.25"}, {"LVMX", "0.8"}, {"LMX", "1.1"},   {"LMY", "0.9"},
      {"SSZ1", "0.02"}, {"SSZ2", "0.01"}, {"SSZ3", "0.3"}, {"SSZ4", "-0.2"}};
  for (const auto& [k, v] : scale) text = with_value(text, k, v);
  text = with_line(text, "SCALING_COEFFICIENTS", "LMUV = 0.4 $ friction decay with slip speed");
  const TirFile t = parse_tir(text, "scaled.tir");
  ASSERT_EQ(t.p.LMUV, 0.4);
  ASSERT_EQ(t.p.LKZC, 1.25);
  expect_agreement("scaled", text, with_flags(operating_points(t, 16.6), true));
}

TEST_F(Mf61Reference, LowAndNegativeSpeeds) {
  const std::string text = slurp(kData);
  std::vector<Point> pts;
  for (double vx : {-16.6, -4.0, -0.7, 0.0, 0.2, 0.5, 0.99, 1.0, 1.5, 3.0}) {
    const auto at = operating_points(sample(), vx);
    for (std::size_t i = 0; i < at.size(); i += 7) {
      pts.push_back({at[i], true, true, true});
      pts.push_back({at[i], false, true, true});
      pts.push_back({at[i], true, false, false});
    }
  }
  expect_agreement("low_speed", text, pts);
}

TEST_F(Mf61Reference, Mf52Variant) {
  std::string text = with_value(slurp(kData), "FITTYP", "6");
  text = with_line(text, "LATERAL_COEFFICIENTS", "PHY3 = 0.012");
  text = with_line(text, "SCALING_COEFFICIENTS", "LGAX = 0.9\nLGAY = 1.2\nLGAZ = 0.8");
  const TirFile t = parse_tir(text, "mf52.tir");
  ASSERT_EQ(t.version, MfVersion::MF52);
  expect_agreement("mf52", text, with_flags(operating_points(t, 16.6), true));
}

// ---------------------------------------------------------------------------------
// Identities
// ---------------------------------------------------------------------------------

MfInput at(double fz, double kappa, double alpha, double gamma = 0.0, double vx = 16.6, double p = 0.0) {
  return {fz, kappa, alpha, gamma, vx, p, 0.0};
}

TEST(Mf61Identities, FxAtMinusShxIsSvx) {
  const TirFile& t = sample();
  for (double fz : {1500.0, 4000.0, 6752.0, 11000.0})
    for (double gamma : {-0.05, 0.0, 0.08})
      for (double p : {220000.0, 260000.0, 300000.0}) {
        const double shx = evaluate(t, at(fz, 0.0, 0.0, gamma, 16.6, p)).terms.shx;
        const MfOutput r = evaluate(t, at(fz, -shx, 0.0, gamma, 16.6, p));
        EXPECT_EQ(r.terms.shx, shx);
        EXPECT_EQ(r.terms.gxa, 1.0);
        EXPECT_EQ(r.fx, r.terms.svx) << fz << " " << gamma << " " << p;
        EXPECT_NE(r.fx, 0.0);
      }
}

TEST(Mf61Identities, SlipStiffnessIsTheSlopeOfFx0AtTheShift) {
  const TirFile& t = sample();
  for (double fz : {1500.0, 6752.0, 11000.0})
    for (double gamma : {0.0, 0.06})
      for (double p : {220000.0, 300000.0}) {
        const MfOutput r0 = evaluate(t, at(fz, 0.0, 0.0, gamma, 16.6, p));
        const double k0 = -r0.terms.shx, h = 1e-5;
        const double slope =
            (evaluate(t, at(fz, k0 + h, 0.0, gamma, 16.6, p)).fx - evaluate(t, at(fz, k0 - h, 0.0, gamma, 16.6, p)).fx) /
            (2.0 * h);
        EXPECT_NEAR(slope / r0.kxk, 1.0, 1e-6) << fz << " " << gamma << " " << p;
        // The same at kappa = 0 when the shifts are zero.
      }
  std::string text = with_value(with_value(slurp(kData), "PHX1", "0"), "PHX2", "0");
  const TirFile z = parse_tir(text, "noshift.tir");
  const double h = 1e-5;
  const MfOutput r = evaluate(z, at(6000.0, 0.0, 0.0));
  EXPECT_EQ(r.terms.shx, 0.0);
  const double slope = (evaluate(z, at(6000.0, h, 0.0)).fx - evaluate(z, at(6000.0, -h, 0.0)).fx) / (2.0 * h);
  EXPECT_NEAR(slope / r.kxk, 1.0, 1e-6);
}

TEST(Mf61Identities, CorneringStiffnessIsTheSlopeOfFy0AtTheShift) {
  const TirFile& t = sample();
  for (double fz : {1500.0, 6752.0, 11000.0})
    for (double gamma : {-0.05, 0.0, 0.06}) {
      const MfOutput r0 = evaluate(t, at(fz, 0.0, 0.0, gamma));
      const double a0 = -r0.terms.shy;  // alpha* at alpha_y = 0
      const double h = 1e-6;
      const double fp = evaluate(t, at(fz, 0.0, std::atan(a0 + h), gamma)).fy;
      const double fm = evaluate(t, at(fz, 0.0, std::atan(a0 - h), gamma)).fy;
      EXPECT_NEAR((fp - fm) / (2.0 * h) / r0.kya, 1.0, 1e-6) << fz << " " << gamma;
    }
}

TEST(Mf61Identities, WeightsAreOneWithoutTheOtherSlip) {
  const TirFile& t = sample();
  for (double fz : {1000.0, 6752.0, 14000.0})
    for (double gamma : {-0.08, 0.0, 0.1})
      for (double s = -0.5; s <= 0.5; s += 0.05) {
        const MfOutput lon = evaluate(t, at(fz, s, 0.0, gamma));
        EXPECT_EQ(lon.terms.gxa, 1.0) << fz << " " << gamma << " " << s;
        EXPECT_EQ(lon.fx, lon.terms.fx0);
        const MfOutput lat = evaluate(t, at(fz, 0.0, 0.6 * s, gamma));
        EXPECT_EQ(lat.terms.gyk, 1.0) << fz << " " << gamma << " " << s;
        EXPECT_EQ(lat.terms.svyk, 0.0);
        EXPECT_EQ(lat.fy, lat.terms.fy0);
      }
  // With both slips the weights fall below 1.
  const MfOutput both = evaluate(t, at(6752.0, 0.1, 0.1));
  EXPECT_LT(both.terms.gxa, 1.0);
  EXPECT_LT(both.terms.gyk, 1.0);
}

// Zeroing every asymmetric coefficient makes the tire symmetric.
std::string symmetric_text() {
  std::string text = slurp(kData);
  for (const char* k : {"PHX1", "PHX2", "PVX1", "PVX2", "PEX4", "PHY1", "PHY2", "PVY1", "PVY2", "PVY3", "PVY4", "PEY3",
                        "PEY4", "PKY6", "PKY7", "RHX1", "RHY1", "RHY2", "RVY1", "RVY2", "RVY3", "RVY4", "RVY5", "RVY6",
                        "RBY3", "QHZ1", "QHZ2", "QHZ3", "QHZ4", "QEZ4", "QEZ5", "QDZ6", "QDZ7", "SSZ1"})
    text = with_value(text, k, "0");
  return text;
}

TEST(Mf61Identities, SymmetricWhereTheAsymmetricCoefficientsAreZeroed) {
  const TirFile t = parse_tir(symmetric_text(), "symmetric.tir");
  for (double fz : {2000.0, 6752.0, 12000.0})
    for (double x = 0.0; x <= 0.5; x += 0.025) {
      const MfOutput kp = evaluate(t, at(fz, x, 0.0)), km = evaluate(t, at(fz, -x, 0.0));
      const double fxpeak = kp.mux * fz;
      EXPECT_NEAR(kp.fx, -km.fx, 1e-12 * fxpeak) << fz << " " << x;
      EXPECT_NEAR(kp.fy, 0.0, 1e-12 * fxpeak);
      const double a = 0.6 * x;
      const MfOutput ap = evaluate(t, at(fz, 0.0, a)), am = evaluate(t, at(fz, 0.0, -a));
      const double fypeak = std::abs(ap.muy) * fz;
      EXPECT_NEAR(ap.fy, -am.fy, 1e-12 * fypeak) << fz << " " << a;
      EXPECT_NEAR(ap.mz, -am.mz, 1e-12 * fypeak * 0.1) << fz << " " << a;
      EXPECT_NEAR(ap.fx, 0.0, 1e-12 * fypeak);
      // Combined: F_x even in alpha, F_y odd in alpha and even in kappa.
      const double k = 0.5 * x;
      const MfOutput pp = evaluate(t, at(fz, k, a)), pm = evaluate(t, at(fz, k, -a)), mp = evaluate(t, at(fz, -k, a));
      EXPECT_NEAR(pp.fx, pm.fx, 1e-12 * fxpeak);
      EXPECT_NEAR(pp.fy, -pm.fy, 1e-12 * fypeak);
      EXPECT_NEAR(pp.fy, mp.fy, 1e-12 * fypeak);
    }
  // The sample tyre itself is not symmetric.
  EXPECT_GT(std::abs(evaluate(sample(), at(6752.0, 0.05, 0.0)).fx + evaluate(sample(), at(6752.0, -0.05, 0.0)).fx), 1.0);
}

TEST(Mf61Identities, RoadFrictionMethodsAreWhatTheyClaim) {
  const TirFile& t = sample();
  const std::string text = with_value(with_value(slurp(kData), "LMUX", "0.6"), "LMUY", "0.6");
  const TirFile low = parse_tir(text, "low.tir");
  for (double kappa : {-0.3, -0.05, 0.0, 0.02, 0.2})
    for (double alpha : {-0.2, 0.0, 0.03, 0.15}) {
      const MfInput in = at(5000.0, kappa, alpha, 0.03);
      MfOptions o;
      o.mu_ratio = 0.6;
      const MfOutput scaled = evaluate(t, in, o), file = evaluate(low, in);
      EXPECT_EQ(scaled.fx, file.fx);  // mu/mu0 on LMUX, LMUY is the file's own scaling
      EXPECT_EQ(scaled.fy, file.fy);
      EXPECT_EQ(scaled.mz, file.mz);
      const MfOutput nominal = evaluate(t, in);
      o.friction = RoadFriction::SimilarityLinear;
      const MfOutput lin = evaluate(t, in, o);
      EXPECT_EQ(lin.fx, 0.6 * nominal.fx);
      EXPECT_EQ(lin.fy, 0.6 * nominal.fy);
      EXPECT_EQ(lin.mz, 0.6 * nominal.mz);
      EXPECT_EQ(lin.kxk, 0.6 * nominal.kxk);
      o.friction = RoadFriction::SimilarityPacejka;
      const MfOutput pac = evaluate(t, in, o);
      const MfOutput stretched = evaluate(t, at(5000.0, kappa / 0.6, std::atan(std::tan(alpha) / 0.6), 0.03));
      EXPECT_EQ(pac.fx, 0.6 * stretched.fx);
      EXPECT_EQ(pac.fy, 0.6 * stretched.fy);
      EXPECT_EQ(pac.mz, 0.6 * stretched.mz);
      EXPECT_EQ(pac.kxk, nominal.kxk);  // the slip stiffness is kept
    }
  // Pacejka's similarity keeps the slope at the origin and scales the peak by mu/mu0.
  MfOptions o;
  o.mu_ratio = 0.4;
  o.friction = RoadFriction::SimilarityPacejka;
  double peak = 0.0, peak0 = 0.0;
  for (double k = 0.0; k <= 1.0; k += 0.001) {
    peak = std::max(peak, evaluate(t, at(5000.0, k, 0.0), o).fx);
    peak0 = std::max(peak0, evaluate(t, at(5000.0, k, 0.0)).fx);
  }
  EXPECT_NEAR(peak / peak0, 0.4, 0.01);
  // No friction, no force.
  for (double mu : {0.0, -1.0, std::nan("")}) {
    o.mu_ratio = mu;
    const MfOutput r = evaluate(t, at(5000.0, 0.1, 0.1), o);
    EXPECT_EQ(r.fx, 0.0);
    EXPECT_EQ(r.fy, 0.0);
    EXPECT_EQ(r.mz, 0.0);
  }
}

TEST(Mf61Identities, NonSiUnitsGiveTheSameTire) {
  // The sample file rewritten in mm, kN, bar and deg.
  std::string text = slurp(kData);
  text = with_value(text, "LENGTH", "'mm'");
  text = with_value(text, "FORCE", "'kN'");
  text = with_value(text, "ANGLE", "'deg'");
  text = with_line(text, "UNITS", "PRESSURE = 'bar'");
  const TirFile& si = sample();
  const auto put = [&](const char* key, double factor) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", si.coefficient(key) * factor);
    text = with_value(text, key, buf);
  };
  for (const char* k : {"UNLOADED_RADIUS", "WIDTH", "RIM_RADIUS", "RIM_WIDTH", "BOTTOM_OFFST", "ROAD_INCREMENT",
                        "ELLIPS_MAX_STEP", "LONGVL", "VXLOW"})
    put(k, 1000.0);
  for (const char* k : {"FNOMIN", "FZMIN", "FZMAX"}) put(k, 1e-3);
  for (const char* k : {"VERTICAL_STIFFNESS", "VERTICAL_DAMPING", "BOTTOM_STIFF", "LONGITUDINAL_STIFFNESS",
                        "LATERAL_STIFFNESS"})
    put(k, 1e-6);
  for (const char* k : {"INFLPRES", "NOMPRES", "PRESMIN", "PRESMAX"}) put(k, 1e-5);
  for (const char* k : {"ALPMIN", "ALPMAX", "CAMMIN", "CAMMAX"}) put(k, 180.0 / 3.14159265358979323846);
  put("YAW_STIFFNESS", 3.14159265358979323846 / 180.0);
  put("GRAVITY", 1000.0);
  for (const char* k : {"IXX", "IYY", "BELT_IXX", "BELT_IYY"}) put(k, 1e6);
  const TirFile t = parse_tir(text, "mm.tir");
  EXPECT_NEAR(t.p.UNLOADED_RADIUS, si.p.UNLOADED_RADIUS, 1e-15);
  EXPECT_NEAR(t.p.YAW_STIFFNESS, si.p.YAW_STIFFNESS, 1e-9);
  EXPECT_NEAR(t.p.GRAVITY, si.p.GRAVITY, 1e-12);
  EXPECT_NEAR(t.p.IYY, si.p.IYY, 1e-12);
  EXPECT_NEAR(t.p.ALPMAX, si.p.ALPMAX, 1e-15);
  for (const MfInput& in : operating_points(si, 16.6)) {
    MfInput big = in;
    big.fz *= 1.3;  // some beyond FZMAX, alpha and gamma clamped at times
    big.alpha *= 9.0;
    for (const MfInput& x : {in, big}) {
      const MfOutput a = evaluate(si, x), b = evaluate(t, x);
      EXPECT_NEAR(a.fx, b.fx, 1e-9 * 12000.0);
      EXPECT_NEAR(a.fy, b.fy, 1e-9 * 12000.0);
      EXPECT_NEAR(a.mz, b.mz, 1e-9 * 200.0);
      EXPECT_NEAR(a.my, b.my, 1e-9 * 100.0);
      EXPECT_NEAR(a.effective_radius, b.effective_radius, 1e-12);
      EXPECT_NEAR(a.loaded_radius, b.loaded_radius, 1e-12);
    }
  }
}

TEST(Mf61Identities, LowSpeedModelAndLimits) {
  const TirFile& t = sample();
  // At a standstill every force and moment is reduced to zero.
  const MfOutput still = evaluate(t, at(6000.0, 0.3, 0.2, 0.05, 0.0));
  EXPECT_EQ(still.fx, 0.0);
  EXPECT_EQ(still.fy, 0.0);
  EXPECT_EQ(still.mz, 0.0);
  EXPECT_EQ(still.my, 0.0);
  // The reductions end continuously at VXLOW.
  const double v = t.p.VXLOW;
  const MfOutput below = evaluate(t, at(6000.0, 0.05, 0.05, 0.02, v * (1 - 1e-9)));
  const MfOutput above = evaluate(t, at(6000.0, 0.05, 0.05, 0.02, v * (1 + 1e-9)));
  EXPECT_NEAR(below.fx, above.fx, 1e-4);
  EXPECT_NEAR(below.fy, above.fy, 1e-4);
  EXPECT_NEAR(below.mz, above.mz, 1e-5);
  MfOptions off;
  off.low_speed = false;
  EXPECT_NE(evaluate(t, at(6000.0, 0.05, 0.05, 0.0, 0.5), off).fx, evaluate(t, at(6000.0, 0.05, 0.05, 0.0, 0.5)).fx);
  // Clamping to the file's ranges, and its switch.
  EXPECT_EQ(evaluate(t, at(30000.0, 0.05, 0.02)).fx, evaluate(t, at(t.p.FZMAX, 0.05, 0.02)).fx);
  EXPECT_EQ(evaluate(t, at(6000.0, 1.7, 0.02)).fx, evaluate(t, at(6000.0, t.p.KPUMAX, 0.02)).fx);
  EXPECT_EQ(evaluate(t, at(6000.0, 0.0, 1.2)).fy, evaluate(t, at(6000.0, 0.0, t.p.ALPMAX)).fy);
  EXPECT_EQ(evaluate(t, at(6000.0, 0.0, 0.05, 0.3)).fy, evaluate(t, at(6000.0, 0.0, 0.05, t.p.CAMMAX)).fy);
  EXPECT_EQ(evaluate(t, at(6000.0, 0.1, 0.05, 0.0, 16.6, 500000.0)).fx,
            evaluate(t, at(6000.0, 0.1, 0.05, 0.0, 16.6, t.p.PRESMAX)).fx);
  MfOptions free;
  free.clamp_inputs = false;
  EXPECT_NE(evaluate(t, at(30000.0, 0.05, 0.02), free).fx, evaluate(t, at(t.p.FZMAX, 0.05, 0.02), free).fx);
  // The pressure input 0 is the file's INFLPRES.
  EXPECT_EQ(evaluate(t, at(6000.0, 0.1, 0.05, 0.0, 16.6, 0.0)).fx,
            evaluate(t, at(6000.0, 0.1, 0.05, 0.0, 16.6, t.p.INFLPRES)).fx);
  // E <= 1: a curvature above 1 is limited only with limit_curvature.
  const TirFile e = parse_tir(with_value(slurp(kData), "PEX1", "1.5"), "e.tir");
  EXPECT_EQ(evaluate(e, at(6000.0, -0.2, 0.0)).terms.ex, 1.0);  // braking: (1 + PEX4) PEX1 > 1
  MfOptions raw;
  raw.limit_curvature = false;
  EXPECT_GT(evaluate(e, at(6000.0, -0.2, 0.0), raw).terms.ex, 1.0);
  // Backwards: F_x0 and F_y0 change sign.
  const MfOutput fwd = evaluate(t, at(6000.0, 0.1, 0.05, 0.0, 10.0), no_limits());
  const MfOutput back = evaluate(t, at(6000.0, 0.1, 0.05, 0.0, -10.0), no_limits());
  EXPECT_EQ(fwd.terms.fx0, -back.terms.fx0);
  EXPECT_EQ(fwd.terms.alpha_star, -back.terms.alpha_star);
}

TEST(Mf61Identities, RadiiSatisfyTheirEquations) {
  const TirFile& t = sample();
  const auto& p = t.p;
  for (double fz : {500.0, 3000.0, 6752.0, 12000.0})
    for (double kappa : {-0.2, 0.0, 0.1}) {
      const MfOutput r = evaluate(t, at(fz, kappa, 0.05, 0.0, 20.0));
      // omega = V (1 + kappa) / R_e at the fixed point.
      EXPECT_NEAR(r.omega * r.effective_radius, 20.0 * (1.0 + kappa), 1e-6);
      // The deflection carries the load (A3.3).
      const double x = r.deflection / p.UNLOADED_RADIUS;
      const double qfz1 = std::sqrt(std::pow(p.VERTICAL_STIFFNESS * p.UNLOADED_RADIUS / p.FNOMIN, 2) - 4.0 * p.Q_FZ2);
      const double ext = (1.0 + p.Q_V2 * (p.UNLOADED_RADIUS / p.LONGVL) * std::abs(r.omega) -
                          std::pow(p.Q_FCX * r.fx / p.FNOMIN, 2) - std::pow(p.Q_FCY * r.fy / p.FNOMIN, 2)) *
                         p.FNOMIN;
      EXPECT_NEAR((qfz1 * x + p.Q_FZ2 * x * x) * ext, fz, 1e-9 * fz);
      const double romega = p.UNLOADED_RADIUS * (p.Q_RE0 + p.Q_V1 * std::pow(r.omega * p.UNLOADED_RADIUS / p.LONGVL, 2));
      EXPECT_NEAR(r.loaded_radius, romega - r.deflection, 1e-15);
      EXPECT_LT(r.effective_radius, p.UNLOADED_RADIUS);
      EXPECT_LT(r.loaded_radius, p.UNLOADED_RADIUS);
    }
  // MF 6.2 without its extra coefficients is the MF 6.1 relation: the same radius.
  const TirFile t62 = parse_tir(with_value(slurp(kData), "FITTYP", "62"), "62.tir");
  for (double fz : {800.0, 6752.0, 15000.0}) {
    const MfOutput a = evaluate(t, at(fz, 0.05, 0.05)), b = evaluate(t62, at(fz, 0.05, 0.05));
    EXPECT_EQ(a.fx, b.fx);
    EXPECT_NEAR(a.loaded_radius, b.loaded_radius, 1e-12);
  }
  // Without a vertical stiffness there are no radii.
  const TirFile nz = parse_tir(with_value(slurp(kData), "VERTICAL_STIFFNESS", "0"), "nz.tir");
  EXPECT_TRUE(std::isnan(evaluate(nz, at(5000.0, 0.0, 0.0)).loaded_radius));
}

TEST(Mf61Identities, FiniteOnHostilePoints) {
  const TirFile& t = sample();
  const double big = 1e300;
  for (double fz : {-1.0, 0.0, 1e-300, 6752.0, big})
    for (double kappa : {-big, -1.0, 0.0, 1e-12, big})
      for (double alpha : {-1.5707963267948966, -0.3, 0.0, 1.0})
        for (double vx : {-big, -1.0, 0.0, 1e-9, 30.0}) {
          const MfOutput r = evaluate(t, at(fz, kappa, alpha, 0.05, vx));
          EXPECT_TRUE(std::isfinite(r.fx) && std::isfinite(r.fy) && std::isfinite(r.mz))
              << fz << " " << kappa << " " << alpha << " " << vx;
        }
}

}  // namespace

// evaluate_longitudinal (the quarter car's per-step call) is evaluate()'s F_x, mu_x and
// K_xk bit for bit: every road-friction method and ratio, the options on and off, loads
// from 0 past FZMAX, slips past the ranges, low and negative speeds, camber, pressure,
// and the MF 5.2 variant.
TEST(Mf61Longitudinal, IsEvaluatesLongitudinalOutputBitForBit) {
  const std::string text = with_value(slurp(kData), "FITTYP", "6");
  const TirFile mf52 = parse_tir(text, "mf52.tir");
  int n = 0;
  for (const TirFile* t : {&sample(), &mf52})
    for (RoadFriction rf : {RoadFriction::ScalingFactors, RoadFriction::SimilarityLinear, RoadFriction::SimilarityPacejka})
      for (double ratio : {1.0, 0.6, 1.3, 0.0, std::nan("")})
        for (bool limits : {true, false})
          for (double fz : {0.0, 800.0, 4000.0, 9000.0, 30000.0})
            for (double kappa : {-1.5, -0.3, -0.05, 0.0, 0.02, 0.2, 2.0})
              for (double alpha : {0.0, -0.1, 0.05})
                for (double vx : {16.6, 0.3, 0.0, -5.0}) {
                  MfOptions o = limits ? MfOptions{} : no_limits();
                  o.friction = rf;
                  o.mu_ratio = ratio;
                  const MfInput in = at(fz, kappa, alpha, alpha == 0.0 ? 0.0 : 0.02, vx, alpha < 0.0 ? 2.6e5 : 0.0);
                  const MfOutput full = evaluate(*t, in, o);
                  const tl::tire::MfLongitudinal lon = tl::tire::evaluate_longitudinal(*t, in, o);
                  ASSERT_EQ(bits(lon.fx), bits(full.fx)) << fz << " " << kappa << " " << alpha << " " << vx << " " << ratio;
                  ASSERT_EQ(bits(lon.mux), bits(full.mux));
                  ASSERT_EQ(bits(lon.kxk), bits(full.kxk));
                  ++n;
                }
  EXPECT_EQ(n, 2 * 3 * 5 * 2 * 5 * 7 * 3 * 4);
}

// The same with the caller's memo of the load terms and the operating point
// (tire::MfLoadMemo, the quarter car's call): one memo carried through the whole sweep
// (both tires, every option, so it is refilled and reused in every order), each point
// evaluated twice in a row (the second time from the memo), and again with only the slip
// changing (the quarter car's case): evaluate()'s doubles each time.
TEST(Mf61Longitudinal, MemoGivesTheSameBits) {
  const std::string text = with_value(slurp(kData), "FITTYP", "6");
  const TirFile mf52 = parse_tir(text, "mf52.tir");
  // LMUV: lambda*_mu depends on the slip speed, so the point is not memoised there.
  const TirFile lmuv = parse_tir(with_line(slurp(kData), "SCALING_COEFFICIENTS", "LMUV = 0.4"), "lmuv.tir");
  ASSERT_EQ(lmuv.p.LMUV, 0.4);
  tl::tire::MfLoadMemo memo;
  int n = 0;
  for (const TirFile* t : {&sample(), &mf52, &lmuv, &sample()})
    for (RoadFriction rf : {RoadFriction::ScalingFactors, RoadFriction::SimilarityLinear, RoadFriction::SimilarityPacejka})
      for (double ratio : {1.0, 0.6, 0.0})
        for (bool limits : {true, false})
          for (double fz : {0.0, 800.0, 6749.280000000001, 6749.280000000002, 30000.0})
            for (double alpha : {0.0, -0.1})
              for (double vx : {16.6, 0.3, -5.0})
                for (double kappa : {-1.5, -0.3, -0.05, 0.0, 0.02, 2.0})
                  for (int again = 0; again < 2; ++again) {
                    MfOptions o = limits ? MfOptions{} : no_limits();
                    o.friction = rf;
                    o.mu_ratio = ratio;
                    const MfInput in = at(fz, kappa, alpha, alpha == 0.0 ? 0.0 : 0.02, vx, alpha < 0.0 ? 2.6e5 : 0.0);
                    const MfOutput full = evaluate(*t, in, o);
                    const tl::tire::MfLongitudinal lon = tl::tire::evaluate_longitudinal(*t, in, o, memo);
                    ASSERT_EQ(bits(lon.fx), bits(full.fx)) << fz << " " << kappa << " " << alpha << " " << vx << " " << ratio;
                    ASSERT_EQ(bits(lon.mux), bits(full.mux));
                    ASSERT_EQ(bits(lon.kxk), bits(full.kxk));
                    ++n;
                  }
  EXPECT_EQ(n, 4 * 3 * 3 * 2 * 5 * 2 * 3 * 6 * 2);
}

// The memo as the inputs change one at a time in a random order (so most calls reuse it
// and every input in turn invalidates it): load, pressure, slip angle, camber, the sign and
// size of V_cx, road friction (ratio and method), each option (alpha* included), the file;
// evaluate()'s F_x, mu_x and K_xk bit for bit at every call.
TEST(Mf61Longitudinal, MemoFollowsEveryInputChange) {
  const std::string text = with_value(slurp(kData), "FITTYP", "6");
  const TirFile mf52 = parse_tir(text, "mf52.tir");
  const TirFile* files[] = {&sample(), &mf52};
  std::uint64_t lcg = 987654321;
  auto pick = [&lcg](int n) {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((lcg >> 33) % static_cast<std::uint64_t>(n));
  };
  const double loads[] = {6749.280000000001, 6749.280000000002, 800.0, 0.0, 30000.0};
  const double pressures[] = {0.0, 2.2e5, 2.6e5};
  const double alphas[] = {0.0, -0.0, 0.05, -0.1};
  const double gammas[] = {0.0, 0.02, -0.03};
  const double speeds[] = {16.6, 0.3, 0.0, -5.0, -0.0};
  const double ratios[] = {1.0, 0.6, 1.3, 0.0};
  const RoadFriction methods[] = {RoadFriction::ScalingFactors, RoadFriction::SimilarityLinear,
                                  RoadFriction::SimilarityPacejka};
  MfOptions o;
  MfInput in = at(loads[0], 0.0, 0.0);
  const TirFile* t = files[0];
  tl::tire::MfLoadMemo memo;
  for (int i = 0; i < 20000; ++i) {
    switch (pick(14)) {
      case 0: in.fz = loads[pick(5)]; break;
      case 1: in.pressure = pressures[pick(3)]; break;
      case 2: in.alpha = alphas[pick(4)]; break;
      case 3: in.gamma = gammas[pick(3)]; break;
      case 4: in.vx = speeds[pick(5)]; break;
      case 5: o.mu_ratio = ratios[pick(4)]; break;
      case 6: o.friction = methods[pick(3)]; break;
      case 7: o.low_speed = !o.low_speed; break;
      case 8: o.clamp_inputs = !o.clamp_inputs; break;
      case 9: o.limit_curvature = !o.limit_curvature; break;
      case 10: o.use_alpha_star = !o.use_alpha_star; break;
      case 11: t = files[pick(2)]; break;
      default: break;  // the slip alone (the quarter car's usual call)
    }
    in.kappa = -1.6 + 0.2 * pick(19);  // past KPUMIN and KPUMAX
    in.vx = pick(8) == 0 ? -in.vx : in.vx;
    const MfOutput full = evaluate(*t, in, o);
    const tl::tire::MfLongitudinal lon = tl::tire::evaluate_longitudinal(*t, in, o, memo);
    ASSERT_EQ(bits(lon.fx), bits(full.fx)) << i << " fz " << in.fz << " kappa " << in.kappa << " alpha " << in.alpha
                                           << " vx " << in.vx << " ratio " << o.mu_ratio;
    ASSERT_EQ(bits(lon.mux), bits(full.mux)) << i;
    ASSERT_EQ(bits(lon.kxk), bits(full.kxk)) << i;
  }
}

// evaluate()'s G_xa at alpha* = 0 is 1.0 without 4.E51-4.E54 being evaluated (tire/mf61.cpp,
// gxa_is_one). Written out here as the book has them, they give exactly 1.0 there (G_xa0 /
// G_xa0), so the shortcut is the same double, and F_x = G_xa F_x0 is F_x0 to the bit.
TEST(Mf61Longitudinal, CombinedFactorAtZeroSlipAngleIsExactlyOne) {
  const TirFile& t = sample();
  const tl::tire::MfParams& p = t.p;
  int n = 0;
  for (double fz : {300.0, 4000.0, 6749.280000000001, 9000.0, 17000.0})
    for (double kappa : {-1.0, -0.3, -0.05, -1e-9, 0.0, 1e-9, 0.02, 0.15, 1.0})
      for (double gamma : {0.0, 0.05, -0.1})
        for (double pressure : {0.0, 2.2e5, 3.1e5}) {
          const MfOutput out = evaluate(t, at(fz, kappa, 0.0, gamma, 16.6, pressure), no_limits());
          const double gs = out.terms.gamma_star, dfz = out.terms.dfz;
          const double bxa = (p.RBX1 + p.RBX3 * gs * gs) * std::cos(std::atan(p.RBX2 * out.terms.kappa)) * p.LXAL;
          const double exa = p.REX1 + p.REX2 * dfz, shxa = p.RHX1;
          const double b = bxa * (out.terms.alpha_star + shxa), b0 = bxa * shxa;
          const double gxa0 = std::cos(p.RCX1 * std::atan(b0 - exa * (b0 - std::atan(b0))));
          const double gxa = std::cos(p.RCX1 * std::atan(b - exa * (b - std::atan(b)))) / gxa0;
          ASSERT_EQ(bits(gxa), bits(1.0)) << fz << " " << kappa << " " << gamma;
          ASSERT_EQ(bits(out.terms.gxa), bits(1.0));
          ASSERT_EQ(bits(out.fx), bits(out.terms.fx0));
          ++n;
        }
  EXPECT_EQ(n, 5 * 9 * 3 * 3);
  // Away from alpha* = 0 the factor is evaluated (and below 1 at this slip).
  EXPECT_LT(evaluate(t, at(4000.0, 0.1, 0.05, 0.0), no_limits()).terms.gxa, 1.0);
}
