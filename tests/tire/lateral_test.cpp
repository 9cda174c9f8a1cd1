// Properties of the lateral Magic Formula (direct and Pacejka '89), its sign
// convention and the similarity method.
#include "tractionlab/tire/lateral.hpp"

#include <gtest/gtest.h>
#include "../src/python_ref.hpp"
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>
#include <numbers>
#include <utility>

namespace tl::tire {
namespace {

constexpr double kFz = 4000.0;  // N
constexpr double kDeg = 180.0 / std::numbers::pi;

LateralParams direct(Similarity sim = Similarity::Linear) {
  LateralParams p;
  p.similarity = sim;
  return p;  // B, C, D, E = 10, 1.3, 1, -1
}

// A Pacejka '89 lateral set in the published style (Fz kN, alpha deg, N), with the
// shifts and the asymmetry of E (a8..a14, a16, a17) left at zero so the curve is odd.
Pacejka89LateralCoeffs a89_symmetric() {
  return {1.5, -40.0, 1600.0, 2600.0, 8.7, 0.014, -0.24, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
}

LateralParams pac89(Similarity sim = Similarity::Linear) {
  LateralParams p;
  p.model = Model::Pacejka89;
  p.a89 = a89_symmetric();
  p.similarity = sim;
  return p;
}

// The largest value of f over alpha in [0, 1.5] rad and where it is.
template <class F>
std::pair<double, double> peak(F f) {
  double best = -1e300, at = 0.0;
  for (int i = 0; i <= 150000; ++i) {
    const double a = i * 1e-5;
    const double v = f(a);
    if (v > best) best = v, at = a;
  }
  return {best, at};
}

TEST(LateralMf, OddInSlipAngleWithoutShifts) {
  for (const auto& p : {direct(), pac89(), direct(Similarity::Pacejka), pac89(Similarity::Pacejka)}) {
    for (double a : {0.001, 0.02, 0.1, 0.3, 1.0, 1.5}) {
      for (double mu : {0.3, 1.0}) {
        EXPECT_DOUBLE_EQ(lateral_curve(p, -a, kFz, mu), -lateral_curve(p, a, kFz, mu)) << a;
        EXPECT_GT(lateral_curve(p, a, kFz, mu), 0.0);  // fy has the sign of alpha
      }
    }
    EXPECT_EQ(lateral_curve(p, 0.0, kFz, 0.8), 0.0);
  }
}

TEST(LateralMf, SignConventionAPatchSlidingLeftIsPushedRight) {
  // Wheel rolling forward at 20 m/s, patch sliding left at 1 m/s: alpha < 0, fy < 0.
  const double alpha = slip_angle(20.0, 1.0);
  EXPECT_NEAR(alpha, -std::atan(1.0 / 20.0), 1e-15);
  EXPECT_LT(lateral_curve(direct(), alpha, kFz, 0.9), 0.0);
  // Rolling backwards the same way: alpha uses |v_cx|, so the force still opposes v_cy.
  EXPECT_NEAR(slip_angle(-20.0, 1.0), alpha, 1e-15);
  EXPECT_GT(lateral_curve(direct(), slip_angle(20.0, -1.0), kFz, 0.9), 0.0);
  EXPECT_EQ(slip_angle(0.0, 0.0), 0.0);
  EXPECT_NEAR(slip_angle(0.0, 2.0), -std::numbers::pi / 2.0, 1e-15);
}

TEST(LateralMf, CorneringStiffnessIsBCDFzForTheDirectForm) {
  const auto p = direct();
  EXPECT_NEAR(cornering_stiffness(p, kFz, 1.0), 10.0 * 1.3 * 1.0 * kFz, 1e-6 * kFz);
  EXPECT_NEAR(cornering_stiffness(p, 2500.0, 0.5), 0.5 * 13.0 * 2500.0, 1e-6 * kFz);  // linear similarity: times mu/mu0
  auto q = p;
  q.direct.B = 7.0, q.direct.C = 1.5, q.direct.D = 0.9;
  EXPECT_NEAR(cornering_stiffness(q, kFz, 1.0), 7.0 * 1.5 * 0.9 * kFz, 1e-6 * kFz);
}

TEST(LateralMf, CorneringStiffnessIsThePacejka89BCDFormula) {
  const auto a = a89_symmetric();
  for (double fz_n : {1000.0, 4000.0, 7000.0}) {
    const double fz = fz_n * 1e-3;
    const double bcd_per_deg = a[3] * std::sin(2.0 * std::atan(fz / a[4]));  // N/deg
    EXPECT_NEAR(cornering_stiffness(pac89(), fz_n, 1.0), bcd_per_deg * kDeg, 1e-6 * bcd_per_deg * kDeg) << fz_n;
  }
}

TEST(LateralMf, Pacejka89MatchesTheFormulaWrittenOutWithCamberAndShifts) {
  // Every coefficient non-zero; the curve written out here in the published units.
  Pacejka89LateralCoeffs a{1.5, -40.0, 1600.0, 2600.0, 8.7, 0.014, -0.24, 1.0, -0.03, -0.0013,
                           -0.15, -8.5, -0.29, 17.8, -2.4, 0.01, 0.02, 0.05};
  LateralParams p;
  p.model = Model::Pacejka89;
  p.a89 = a;
  const double fz = 3.5, g = 2.0;  // kN, deg
  for (double alpha_deg : {-8.0, -1.0, 0.5, 3.0, 12.0}) {
    const double C = a[0];
    const double D = fz * (a[1] * fz + a[2]) * (1.0 - a[15] * g * g);
    const double BCD = a[3] * std::sin(2.0 * std::atan(fz / a[4])) * (1.0 - a[5] * std::abs(g));
    const double B = BCD / (C * D);
    const double H = a[8] * fz + a[9] + a[10] * g;
    const double x = alpha_deg + H;
    const double E = (a[6] * fz + a[7]) * (1.0 - (a[16] * g + a[17]) * (x > 0.0 ? 1.0 : -1.0));
    const double V = a[11] * fz + a[12] + (a[13] * fz + a[14]) * g * fz;
    const double Bx1 = B * x;
    const double expected = D * std::sin(C * std::atan(Bx1 - E * (Bx1 - std::atan(Bx1)))) + V;
    EXPECT_NEAR(lateral_nominal(p, alpha_deg / kDeg, fz * 1e3, g / kDeg), expected, 1e-9 * std::abs(D)) << alpha_deg;
  }
}

TEST(LateralMf, PeakIsMuDFzForBothSimilaritiesAndBothForms) {
  for (auto sim : {Similarity::Linear, Similarity::Pacejka}) {
    auto p = direct(sim);
    p.direct.D = 0.95;
    for (double mu : {0.2, 0.5, 1.0}) {
      const auto [pk, at] = peak([&](double a) { return lateral_curve(p, a, kFz, mu); });
      EXPECT_NEAR(pk, mu * 0.95 * kFz, 1e-6 * kFz) << "mu " << mu;
      EXPECT_NEAR(lateral_peak_force(p, kFz, mu), mu * 0.95 * kFz, 1e-9);
      EXPECT_NEAR(lateral_peak_slip(p, kFz, mu), at, 2e-5) << "mu " << mu;
    }
    const auto q = pac89(sim);
    const auto a = a89_symmetric();
    const double D = 4.0 * (a[1] * 4.0 + a[2]);  // N at 4 kN
    for (double mu : {0.3, 1.0}) {
      const auto [pk, at] = peak([&](double x) { return lateral_curve(q, x, kFz, mu); });
      EXPECT_NEAR(pk, mu * D, 1e-6 * D) << "mu " << mu;
      EXPECT_NEAR(lateral_peak_force(q, kFz, mu), mu * D, 1e-9 * D);
      EXPECT_NEAR(lateral_peak_slip(q, kFz, mu), at, 2e-5) << "mu " << mu;
    }
  }
}

TEST(LateralMf, DefaultShape) {
  // B, C, D, E = 10, 1.3, 1, -1: peak D F_z at 0.186 rad (10.6 deg), 0.91 D F_z at 90 deg.
  const auto p = direct();
  EXPECT_NEAR(lateral_peak_slip(p, kFz, 1.0), 0.1857, 1e-3);
  EXPECT_NEAR(lateral_curve(p, std::numbers::pi / 2.0, kFz, 1.0) / kFz, 0.910, 1e-3);
}

TEST(LateralMf, LinearSimilarityIsLinearInMu) {
  for (const auto& p : {direct(), pac89()}) {
    for (double a : {0.03, 0.15, 0.6}) {
      const double f1 = lateral_curve(p, a, kFz, 1.0);
      EXPECT_DOUBLE_EQ(lateral_curve(p, a, kFz, 0.3), 0.3 * f1);
      EXPECT_NEAR(lateral_curve(p, a, kFz, 0.3) + lateral_curve(p, a, kFz, 0.5), lateral_curve(p, a, kFz, 0.8),
                  1e-9 * kFz);
    }
  }
}

TEST(LateralMf, PacejkaSimilarityKeepsCorneringStiffnessAndScalesPeakSlip) {
  for (const auto& p : {direct(Similarity::Pacejka), pac89(Similarity::Pacejka)}) {
    const double c1 = cornering_stiffness(p, kFz, 1.0);
    for (double mu : {0.2, 0.5, 0.8}) {
      EXPECT_NEAR(cornering_stiffness(p, kFz, mu), c1, 1e-6 * c1) << "mu " << mu;
      EXPECT_NEAR(lateral_peak_slip(p, kFz, mu), mu * lateral_peak_slip(p, kFz, 1.0), 1e-12);
    }
  }
}

TEST(LateralMf, ShiftsMoveTheCurve) {
  auto p = direct();
  p.direct.Sh = 0.01, p.direct.Sv = 0.02;
  EXPECT_NEAR(lateral_curve(p, -0.01, kFz, 1.0), 0.02 * kFz, 1e-9);
  EXPECT_NEAR(lateral_peak_force(p, kFz, 0.5), 0.5 * 1.02 * kFz, 1e-9);
}

TEST(LateralMf, CamberEntersOnlyThePacejka89Form) {
  const auto p = direct();
  EXPECT_EQ(lateral_curve(p, 0.1, kFz, 1.0, 0.05), lateral_curve(p, 0.1, kFz, 1.0));
  auto q = pac89();
  q.a89[15] = 0.01;  // D (1 - a15 gamma^2): camber costs peak force
  EXPECT_NEAR(lateral_peak_force(q, kFz, 1.0, 3.0 / kDeg), lateral_peak_force(q, kFz, 1.0) * (1.0 - 0.09), 1e-6);
  q.a89[10] = -0.15;  // Sh from camber: a force at zero slip angle
  EXPECT_NE(lateral_curve(q, 0.0, kFz, 1.0, 2.0 / kDeg), 0.0);
  EXPECT_EQ(lateral_curve(q, 0.0, kFz, 1.0, 0.0), 0.0);
}

TEST(LongitudinalMf, PeakSlipMatchesTheCurve) {
  // The helper the friction ellipse normalises with: the paper's tire peaks at s = 0.18.
  LongitudinalParams p;
  p.direct = {10.0, 1.9, 1.0, 0.97, 0.0, 0.0};
  EXPECT_NEAR(peak_slip(p, kFz, 1.0), 0.1802, 1e-3);
  p.similarity = Similarity::Pacejka;
  EXPECT_NEAR(peak_slip(p, kFz, 0.4), 0.4 * peak_slip(p, kFz, 1.0), 1e-12);
  const auto [pk, at] = peak([&](double s) { return s <= 1.0 ? curve_force(p, s, kFz, 0.4) : 0.0; });
  EXPECT_NEAR(peak_slip(p, kFz, 0.4), at, 2e-5);
  (void)pk;
  // Pacejka '89 longitudinal (slip in percent inside): the helper returns a ratio.
  LongitudinalParams q;
  q.model = Model::Pacejka89;
  q.b89 = {1.65, 0.0, 1688.0, 0.0, 229.0, 0.0, 0.0, 0.0, -10.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const auto [pk89, at89] = peak([&](double s) { return s <= 1.0 ? curve_force(q, s, kFz, 1.0) : 0.0; });
  EXPECT_NEAR(peak_slip(q, kFz, 1.0), at89, 2e-5);
  EXPECT_GT(pk89, 0.0);
}

}  // namespace
}  // namespace tl::tire

namespace tl::tire {
namespace {

// The lateral '89 form with every shift and asymmetry non-zero (S_h from a8, a9, a10;
// S_v from a11..a14; E's sign dependence a16, a17; camber in D and BCD) against the
// published form evaluated independently in Python (tests/tire/p89_reference.py):
// a shift applied in the wrong place, with the wrong unit or sign, would show.
TEST(Pacejka89Lateral, AgreesWithThePythonReferenceWithNonZeroShifts) {
  if (!tl::test::have_python()) GTEST_SKIP() << "python3 not found: the reference check is skipped";
  char buf[512];
  const std::vector<Pacejka89LateralCoeffs> sets = {
      {1.3, -22.1, 1011.0, 1078.0, 1.82, 0.208, 0.0, -0.354, 0.707, 0.028, 0.0, 14.8, 22.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {1.5, -40.0, 1600.0, 2600.0, 8.7, 0.014, -0.24, 1.0, -0.03, -0.0013, -0.15, -8.5, -0.29, 17.8, -2.4, 0.004, 0.05, 0.12}};
  const std::string csv = testing::TempDir() + "tl_p89_lat_" + std::to_string(getpid()) + ".csv";
  int rows = 0;
  {
    std::ofstream out(csv);
    out << "kind";
    for (int i = 0; i < 18; ++i) out << ",a" << i;
    out << ",fz,alpha,gamma,value\n";
    for (const auto& a : sets) {
      LateralParams p;
      p.model = Model::Pacejka89;
      p.a89 = a;
      for (double fz : {1500.0, 4000.0, 7000.0})
        for (double g : {-0.05, 0.0, 0.03}) {
          std::vector<double> alphas;
          for (int i = -60; i <= 60; ++i) alphas.push_back(0.005 * i);
          for (double x : {-1e-4, 1e-4, 0.5, -0.5}) alphas.push_back(x);
          for (double al : alphas) {
            out << "fy";
            for (double c : a) {
              std::snprintf(buf, sizeof buf, ",%.17g", c);
              out << buf;
            }
            std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g\n", fz, al, g, lateral_nominal(p, al, fz, g));
            out << buf;
            ++rows;
          }
        }
    }
  }
  const tl::test::PythonRun ref = tl::test::run_python(std::string(TL_SOURCE_DIR) + "/tests/tire/p89_reference.py", csv);
  std::remove(csv.c_str());
  EXPECT_EQ(ref.status, 0) << ref.output;
  EXPECT_NE(ref.output.find("rows=" + std::to_string(rows)), std::string::npos) << ref.output;
  // Zero slip angle: the force is the published ply-steer / conicity force D sin(C atan(B S_h)) + S_v
  // at zero camber, not 0 and not mirrored.
  LateralParams p;
  p.model = Model::Pacejka89;
  p.a89 = sets[1];
  const double fz = 4.0;  // kN
  const double Sh = sets[1][8] * fz + sets[1][9], Sv = sets[1][11] * fz + sets[1][12];
  EXPECT_NE(lateral_nominal(p, 0.0, 4000.0), 0.0);
  EXPECT_NEAR(lateral_nominal(p, -Sh * std::numbers::pi / 180.0, 4000.0), Sv, 1e-9);  // F_y(alpha = -S_h) = S_v
}

}  // namespace
}  // namespace tl::tire

namespace tl::tire {
namespace {

// tire.lateral.published_y: right. A set fitted in an SAE-based frame (lateral axis to
// the right) is the mirror image of the same tire in this project's frame: the force
// at (alpha, gamma) is minus the published force at (-alpha, -gamma). Checked against
// the published form evaluated directly, for a set with every shift, camber term and
// E asymmetry non-zero; the shift-free set is the same either way.
TEST(Pacejka89Lateral, ARightHandedSetIsMirroredIntoThisFrame) {
  const Pacejka89LateralCoeffs a{1.5, -40.0, 1600.0, 2600.0, 8.7, 0.014, -0.24, 1.0, -0.03, -0.0013,
                                 -0.15, -8.5, -0.29, 17.8, -2.4, 0.004, 0.05, 0.12};
  LateralParams left;
  left.model = Model::Pacejka89;
  left.a89 = a;
  LateralParams right = left;
  right.y_right = true;
  for (double fz : {1500.0, 4000.0, 7000.0})
    for (double g : {-0.05, 0.0, 0.03})
      for (int i = -40; i <= 40; ++i) {
        const double al = 0.0075 * i;
        EXPECT_EQ(lateral_nominal(right, al, fz, g), -pacejka89_lateral(a, fz, -al, -g));
        EXPECT_EQ(lateral_nominal(left, al, fz, g), pacejka89_lateral(a, fz, al, g));
      }
  // Zero slip angle, zero camber: the published ply-steer/conicity force acts to the
  // other side (S_h, S_v non-zero here, so the two readings differ).
  const double f0 = pacejka89_lateral(a, 4000.0, 0.0, 0.0);
  ASSERT_GT(std::abs(f0), 10.0);
  EXPECT_EQ(lateral_nominal(right, 0.0, 4000.0), -f0);
  // F_y(alpha = +S_h) = -S_v mirrored (the published F_y(-S_h) = S_v).
  const double fzk = 4.0, Sh = a[8] * fzk + a[9], Sv = a[11] * fzk + a[12];
  EXPECT_NEAR(lateral_nominal(right, Sh / kDeg, 4000.0), -Sv, 1e-9);
  // The peak slip on each side is where the mirrored curve peaks: the sign-dependent
  // E (a17) of the published positive side serves this frame's negative side.
  for (double dir : {1.0, -1.0}) {
    const double am = lateral_peak_slip(right, 4000.0, 1.0, dir);
    const double am_pub = lateral_peak_slip(left, 4000.0, 1.0, -dir);
    EXPECT_EQ(am, am_pub);
  }
  EXPECT_EQ(lateral_peak_force(right, 4000.0, 1.0, 0.03), lateral_peak_force(left, 4000.0, 1.0, -0.03));
  // Without shifts, camber terms and asymmetry the curve is odd: both readings agree.
  left.a89 = a89_symmetric();
  right.a89 = a89_symmetric();
  for (int i = -40; i <= 40; ++i) EXPECT_EQ(lateral_nominal(right, 0.0075 * i, 4000.0), lateral_nominal(left, 0.0075 * i, 4000.0));
}

}  // namespace
}  // namespace tl::tire
