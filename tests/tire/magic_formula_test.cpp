// Properties of the longitudinal Magic Formula and the similarity method.
#include "tractionlab/tire/magic_formula.hpp"

#include <gtest/gtest.h>

#include "../src/python_ref.hpp"
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace tl::tire {
namespace {

constexpr double kFz = 4000.0;  // N

LongitudinalParams paper(Similarity sim = Similarity::Linear) {
  LongitudinalParams p;
  p.direct = {10.0, 1.9, 1.0, 0.97, 0.0, 0.0};
  p.mu0 = 1.0;
  p.similarity = sim;
  return p;
}

// The largest value of f over s in [0, 1] and where it is.
template <class F>
std::pair<double, double> peak(F f) {
  double best = -1e300, at = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double s = i * 1e-5;
    const double v = f(s);
    if (v > best) best = v, at = s;
  }
  return {best, at};
}

TEST(MagicFormula, ZeroSlipGivesTheVerticalShift) {
  MagicFormulaCoeffs c{10.0, 1.9, 1.0, 0.97, 0.0, 0.04};
  EXPECT_DOUBLE_EQ(mf_direct(c, 0.0), 0.04);
  c.Sh = 0.02;  // with a horizontal shift the curve passes S_v at s = -S_h
  EXPECT_NEAR(mf_direct(c, -0.02), 0.04, 1e-15);
  EXPECT_GT(std::abs(mf_direct(c, 0.0) - 0.04), 0.1);
}

TEST(MagicFormula, OddWithoutShifts) {
  const MagicFormulaCoeffs c{10.0, 1.9, 1.0, 0.97, 0.0, 0.0};
  for (double s : {0.01, 0.05, 0.18, 0.4, 1.0}) EXPECT_DOUBLE_EQ(mf_direct(c, -s), -mf_direct(c, s)) << s;
  const auto p = paper();
  for (double s : {0.02, 0.3}) EXPECT_DOUBLE_EQ(curve_force(p, -s, kFz, 0.7), -curve_force(p, s, kFz, 0.7));
}

TEST(MagicFormula, PaperGoldenPoints) {
  // B, C, D, E = 10, 1.9, 1, 0.97: peak 1.0 F_z near s = 0.18, F(1) = 0.915 F_z.
  const MagicFormulaCoeffs c{10.0, 1.9, 1.0, 0.97, 0.0, 0.0};
  const auto [pk, at] = peak([&](double s) { return mf_direct(c, s); });
  EXPECT_NEAR(pk, 1.0, 1e-6);
  EXPECT_NEAR(at, 0.18, 0.01);
  EXPECT_NEAR(mf_direct(c, 1.0), 0.915, 0.001);
}

TEST(MagicFormula, PeakIsMuDFzForBothSimilarities) {
  for (auto sim : {Similarity::Linear, Similarity::Pacejka}) {
    auto p = paper(sim);
    p.direct.D = 0.95;
    for (double mu : {0.2, 0.5, 1.0}) {
      const auto [pk, at] = peak([&](double s) { return curve_force(p, s, kFz, mu); });
      EXPECT_NEAR(pk, mu * 0.95 * kFz, 1e-6 * kFz) << "mu " << mu;
      EXPECT_NEAR(peak_force(p, kFz, mu), mu * 0.95 * kFz, 1e-9);
      (void)at;
    }
  }
}

TEST(MagicFormula, LinearSimilarityIsLinearInMu) {
  const auto p = paper(Similarity::Linear);
  for (double s : {0.03, 0.15, 0.6}) {
    const double f1 = curve_force(p, s, kFz, 1.0);
    EXPECT_DOUBLE_EQ(curve_force(p, s, kFz, 0.3), 0.3 * f1);
    EXPECT_NEAR(curve_force(p, s, kFz, 0.3) + curve_force(p, s, kFz, 0.5), curve_force(p, s, kFz, 0.8), 1e-9);
  }
}

TEST(MagicFormula, PacejkaSimilarityKeepsSlipStiffnessAndScalesPeakSlip) {
  const auto p = paper(Similarity::Pacejka);
  const double c1 = slip_stiffness(p, kFz, 1.0);
  EXPECT_NEAR(c1, 10.0 * 1.9 * 1.0 * kFz, 1e-3 * c1);  // BCD F_z
  for (double mu : {0.2, 0.5}) EXPECT_NEAR(slip_stiffness(p, kFz, mu), c1, 1e-4 * c1) << mu;
  const auto [pk1, at1] = peak([&](double s) { return curve_force(p, s, kFz, 1.0); });
  const auto [pk3, at3] = peak([&](double s) { return curve_force(p, s, kFz, 0.3); });
  EXPECT_NEAR(at3, 0.3 * at1, 2e-5);
  (void)pk1;
  (void)pk3;
  // while linear similarity scales the stiffness with mu
  EXPECT_NEAR(slip_stiffness(paper(Similarity::Linear), kFz, 0.3), 0.3 * c1, 1e-3 * c1);
}

TEST(MagicFormula, ForceOpposesSlip) {
  const auto p = paper();
  EXPECT_LT(fx(p, 0.1, kFz, 0.8), 0.0);  // braking slip: retarding force
  EXPECT_GT(fx(p, -0.1, kFz, 0.8), 0.0); // driving slip: propulsive force
}

TEST(Pacejka89, LoadDependentCoefficients) {
  // A made-up but typical set: C = 1.65, D = 1.2 F_z(kN) kN-ish, BCD = 250 F_z N/%.
  Pacejka89Coeffs b{1.65, 0.0, 1200.0, 0.0, 250.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0};
  LongitudinalParams p;
  p.model = Model::Pacejka89;
  p.b89 = b;
  for (double fz : {2000.0, 4000.0, 6000.0}) {
    const double fzk = fz / 1000.0;
    EXPECT_DOUBLE_EQ(pacejka89(b, fz, 0.0), 0.0);  // S_v = 0
    const auto [pk, at] = peak([&](double s) { return pacejka89(b, fz, s); });
    EXPECT_NEAR(pk, 1200.0 * fzk, 1e-6 * pk);      // D = (b1 Fz + b2) Fz
    EXPECT_NEAR(slip_stiffness(p, fz, 1.0), 250.0 * fzk * 100.0, 1e-3 * 250.0 * fzk * 100.0);  // BCD per % -> per unit
    EXPECT_DOUBLE_EQ(pacejka89(b, fz, -0.1), -pacejka89(b, fz, 0.1));
    (void)at;
  }
  // Shifts: S_h = b9 Fz + b10 (percent), S_v = b11 Fz + b12 (N), in the published
  // convention (kappa positive in traction, F_x forward): F_x(kappa = -S_h) = S_v.
  // kappa = -1 % is the paper's braking slip s = +0.01; the curve is -F_x.
  b[10] = 1.0;
  b[12] = 50.0;
  EXPECT_NEAR(pacejka89(b, 4000.0, 0.01), -50.0, 1e-9);
  LongitudinalParams pb;
  pb.model = Model::Pacejka89;
  pb.b89 = b;
  EXPECT_NEAR(fx(pb, 0.01, 4000.0, 1.0), 50.0, 1e-9);
  // A free-rolling wheel with S_v alone is pushed forward by S_v (not braked by it).
  Pacejka89Coeffs bv = {1.65, 0.0, 1200.0, 0.0, 250.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 50.0, 0.0};
  EXPECT_DOUBLE_EQ(pacejka89(bv, 4000.0, 0.0), -50.0);
  // S_h > 0 gives a driving force at zero slip: F_x(0) = D sin(C atan(B phi(S_h))) > 0.
  Pacejka89Coeffs bh = {1.65, 0.0, 1200.0, 0.0, 250.0, 0.0, 0.0, 0.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0};
  EXPECT_LT(pacejka89(bh, 4000.0, 0.0), 0.0);
  // b13 makes E depend on the sign of the slip: the curve is no longer odd.
  Pacejka89Coeffs b2 = {1.65, 0.0, 1200.0, 0.0, 250.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.4};
  EXPECT_NE(pacejka89(b2, 4000.0, 0.5), -pacejka89(b2, 4000.0, -0.5));
}


// Against an independent evaluation in the '89 set's own convention (kappa positive in
// traction, F_x forward; tests/tire/p89_reference.py), with shifts, load-dependent E
// and the asymmetry b13 all non-zero, so a mirrored shift or E would show.
TEST(Pacejka89, AgreesWithThePythonReferenceInThePublishedConvention) {
  if (!tl::test::have_python()) GTEST_SKIP() << "python3 not found: the reference check is skipped";
  char buf[512];
  const std::vector<Pacejka89Coeffs> sets = {
      // The set of tests/tire/combined_test.cpp: S_h = 0.01 Fz + 0.05 %, b13 = 0.15.
      {1.65, 0.0, 1688.0, 0.0, 229.0, 0.0, 0.02, -0.3, 0.4, 0.01, 0.05, 0.0, 0.0, 0.15},
      // S_h < 0, S_v = 12 Fz + 40 N, b13 < 0, a load-dependent D and BCD.
      {1.5, -20.0, 1300.0, 15.0, 280.0, 0.05, 0.0, 0.05, -0.8, -0.05, -0.3, 12.0, 40.0, -0.2}};
  const std::string csv = testing::TempDir() + "tl_p89_" + std::to_string(getpid()) + ".csv";
  int rows = 0;
  {
    std::ofstream out(csv);
    out << "kind";
    for (int i = 0; i < 14; ++i) out << ",b" << i;
    out << ",fz,s,value\n";
    const auto row = [&](const char* kind, const Pacejka89Coeffs& b, double fz, double s, double value) {
      out << kind;
      for (double c : b) {
        std::snprintf(buf, sizeof buf, ",%.17g", c);
        out << buf;
      }
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g\n", fz, s, value);
      out << buf;
      ++rows;
    };
    for (const auto& b : sets) {
      LongitudinalParams p;
      p.model = Model::Pacejka89;
      p.b89 = b;
      for (double fz : {1500.0, 3000.0, 4000.0, 6000.0, 8000.0}) {
        for (int i = -100; i <= 100; ++i) {
          const double s = 0.01 * i;
          row("fx", b, fz, s, fx(p, s, fz, p.mu0));
        }
        for (double s : {-3e-3, -5e-4, -1e-5, 1e-5, 5e-4, 3e-3}) row("fx", b, fz, s, fx(p, s, fz, p.mu0));
        for (double dir : {1.0, -1.0}) row("peak", b, fz, dir, peak_slip(p, fz, p.mu0, dir));
      }
    }
  }
  const tl::test::PythonRun ref = tl::test::run_python(std::string(TL_SOURCE_DIR) + "/tests/tire/p89_reference.py", csv);
  std::remove(csv.c_str());
  EXPECT_EQ(ref.status, 0) << ref.output;
  EXPECT_NE(ref.output.find("rows=" + std::to_string(rows)), std::string::npos) << ref.output;
}

}  // namespace
}  // namespace tl::tire
