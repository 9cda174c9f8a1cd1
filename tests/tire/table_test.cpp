// The measured mu-slip table (tire/table.hpp, tire.model: table): interpolation
// identities, shape preservation, the paper's curve reproduced from samples, the
// tire API on a table, the loader's checks (FILE:LINE:COL), and an independent
// re-implementation in Python (tests/tire/table_reference.py; SciPy's PCHIP too
// where SciPy is importable).
#include "tractionlab/tire/table.hpp"

#include <gtest/gtest.h>
#include "../src/python_ref.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/lateral.hpp"
#include "tractionlab/tire/magic_formula.hpp"
#include "tractionlab/tire/transient.hpp"
#include "../src/load_error.hpp"

namespace tl::tire {
namespace {

// A measured-looking braking curve: rise, peak 1.0 at s = 0.15, sliding 0.8 at lock.
MuTable sample_table() {
  return make_table({0.0, 0.02, 0.05, 0.1, 0.15, 0.3, 0.6, 1.0}, {0.0, 0.35, 0.72, 0.95, 1.0, 0.93, 0.85, 0.8});
}

TEST(MuTable, PassesThroughEveryPointWithTheHermiteSlopes) {
  const MuTable t = sample_table();
  ASSERT_EQ(t.d.size(), t.x.size());
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    EXPECT_DOUBLE_EQ(table_value(t, t.x[i]), t.y[i]) << i;
    if (i + 1 < t.x.size()) {
      EXPECT_NEAR(table_slope(t, t.x[i]), t.d[i], 1e-12 * (1.0 + std::abs(t.d[i]))) << i;
    }
  }
  // The peak (a local maximum of the data) gets slope 0; so does the last point.
  EXPECT_EQ(t.d[4], 0.0);
  EXPECT_EQ(t.d.back(), 0.0);
  EXPECT_DOUBLE_EQ(t.peak, 1.0);
  EXPECT_DOUBLE_EQ(t.peak_x, 0.15);
}

TEST(MuTable, IsOddConstantBeyondTheLastPointAndC1Everywhere) {
  const MuTable t = sample_table();
  for (double x : {0.001, 0.013, 0.07, 0.2, 0.55, 0.99}) {
    EXPECT_EQ(table_value(t, -x), -table_value(t, x)) << x;
    EXPECT_EQ(table_slope(t, -x), table_slope(t, x)) << x;
  }
  EXPECT_EQ(table_value(t, 1.0), 0.8);
  EXPECT_EQ(table_value(t, 1.7), 0.8);
  EXPECT_EQ(table_value(t, -3.0), -0.8);
  EXPECT_EQ(table_slope(t, 1.5), 0.0);
  // The slope is continuous at every knot (left and right limits) and at 0 (odd curve:
  // an even slope), and table_slope is the derivative of table_value (central difference).
  const double e = 1e-9;
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    const double x = t.x[i];
    EXPECT_NEAR(table_slope(t, x - e), table_slope(t, x + e), 1e-6) << "knot " << x;
  }
  for (double x = -1.2; x <= 1.2; x += 0.0137) {
    const double h = 1e-7;
    const double fd = (table_value(t, x + h) - table_value(t, x - h)) / (2.0 * h);
    EXPECT_NEAR(table_slope(t, x), fd, 1e-5) << x;
  }
}

TEST(MuTable, KeepsMonotoneDataMonotoneAndNeverOvershoots) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(0.001, 0.2), rise(0.0, 0.3);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> x{0.0}, y{0.0};
    const int n = 3 + trial % 12;
    for (int i = 1; i < n; ++i) {
      x.push_back(x.back() + step(rng));
      // Monotone rising data, with flat runs now and then (trial parity).
      y.push_back(y.back() + ((trial % 2 && i % 3 == 0) ? 0.0 : rise(rng)));
    }
    const MuTable t = make_table(x, y);
    double prev = 0.0;
    for (int k = 0; k <= 4000; ++k) {
      const double xs = x.back() * 1.1 * k / 4000.0, v = table_value(t, xs);
      ASSERT_GE(v, prev - 1e-15) << "trial " << trial << " x " << xs;
      prev = v;
    }
    // Each segment stays between its two values, on any data (here: random, not monotone).
    std::vector<double> z{0.0};
    for (int i = 1; i < n; ++i) z.push_back(rise(rng) * 4.0);
    const MuTable u = make_table(x, z);
    for (std::size_t k = 0; k + 1 < x.size(); ++k)
      for (int j = 0; j <= 50; ++j) {
        const double xs = x[k] + (x[k + 1] - x[k]) * j / 50.0, v = table_value(u, xs);
        ASSERT_GE(v, std::min(z[k], z[k + 1]) - 1e-12);
        ASSERT_LE(v, std::max(z[k], z[k + 1]) + 1e-12);
      }
  }
}

TEST(MuTable, ReproducesAStraightLineExactlyButTheLastSegment) {
  // Equal secants: every interior slope and the end slope at 0 equal the line's slope;
  // the last point's slope is 0 by design (C1 join with the constant extension).
  const MuTable t = make_table({0.0, 0.1, 0.25, 0.4, 0.5}, {0.0, 0.2, 0.5, 0.8, 1.0});
  for (double x = 0.0; x <= 0.4; x += 0.01) EXPECT_NEAR(table_value(t, x), 2.0 * x, 1e-14) << x;
}

TEST(MuTable, ReproducesThePapersCurveFromItsSamples) {
  // The paper's tire (eq. 9, B C D E = 10, 1.9, 1, 0.97) sampled as a measurement would
  // be: every 0.01 up to 0.2 (the peak region), every 0.05 to lock. Bound: the chord
  // through the same points errs at most h^2 max|f''| / 8 on each segment (computed
  // here from eq. 9); the monotone cubic must stay inside that and beat the chord's
  // actual error by a factor 2 (it is third order away from the peak).
  MagicFormulaCoeffs c;
  c.B = 10, c.C = 1.9, c.D = 1.0, c.E = 0.97;
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) x.push_back(0.01 * i);
  for (int i = 0; i <= 16; ++i) x.push_back(0.2 + 0.05 * i);
  for (double s : x) y.push_back(mf_direct(c, s));
  const MuTable t = make_table(x, y);
  double bound = 0.0, err = 0.0, chord = 0.0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const double h = x[k + 1] - x[k];
    double f2 = 0.0;
    for (int j = 1; j < 200; ++j) {
      const double s = x[k] + h * j / 200.0, g = 1e-4;
      f2 = std::max(f2, std::abs(mf_direct(c, s + g) - 2.0 * mf_direct(c, s) + mf_direct(c, s - g)) / (g * g));
      const double lin = y[k] + (y[k + 1] - y[k]) * (s - x[k]) / h;
      err = std::max(err, std::abs(table_value(t, s) - mf_direct(c, s)));
      chord = std::max(chord, std::abs(lin - mf_direct(c, s)));
    }
    bound = std::max(bound, h * h * f2 / 8.0);
  }
  std::printf("paper curve from %zu points: max error %.2e of the peak (chord %.2e, bound %.2e)\n", x.size(), err,
              chord, bound);
  EXPECT_LT(err, bound);
  EXPECT_LT(err, 0.5 * chord);
  // The peak: the sampled peak slip (0.18) is within a grid step of eq. (9)'s (0.1802),
  // and the peak force the largest sample.
  LongitudinalParams p;
  p.model = Model::Table;
  p.table = std::make_shared<const MuTable>(t);
  LongitudinalParams q;
  q.direct = c;
  EXPECT_NEAR(peak_slip(p, 4000.0, 1.0), peak_slip(q, 4000.0, 1.0), 0.01);
  EXPECT_NEAR(peak_force(p, 4000.0, 0.8), 0.8 * 4000.0 * *std::max_element(y.begin(), y.end()), 1e-9);
  // The slip stiffness: the end slope at 0 (slip_stiffness is a central difference at
  // h = 1e-6: of the odd cubic it reads d0 + c2 h, c2 the segment's quadratic
  // coefficient, a few 1e-6 relative), within the chord's O(h) of B C D = 19.
  EXPECT_NEAR(slip_stiffness(p, 4000.0, 1.0) / 4000.0, t.d[0], 1e-5 * t.d[0]);
  EXPECT_NEAR(t.d[0], c.B * c.C * c.D, 0.1 * c.B * c.C * c.D);
}

TEST(MuTable, TheTireFunctionsReadTheTableWithEitherSimilarity) {
  LongitudinalParams p;
  p.model = Model::Table;
  p.table = std::make_shared<const MuTable>(sample_table());
  p.mu0 = 1.0;
  const double fz = 3000.0;
  for (double s : {-0.4, -0.1, 0.0, 0.03, 0.15, 0.5, 1.0}) {
    EXPECT_DOUBLE_EQ(nominal_force(p, s, fz), fz * table_value(*p.table, s));
    EXPECT_DOUBLE_EQ(curve_force(p, s, fz, 0.4), 0.4 * fz * table_value(*p.table, s));  // eq. (10)
    EXPECT_DOUBLE_EQ(fx(p, s, fz, 0.4), -curve_force(p, s, fz, 0.4));
  }
  EXPECT_DOUBLE_EQ(peak_force(p, fz, 0.5), 0.5 * fz);
  EXPECT_DOUBLE_EQ(peak_slip(p, fz, 0.5), 0.15);
  p.similarity = Similarity::Pacejka;  // slip axis stretched by mu/mu0: the peak moves to 0.075
  EXPECT_DOUBLE_EQ(curve_force(p, 0.075, fz, 0.5), 0.5 * fz * 1.0);
  EXPECT_DOUBLE_EQ(peak_slip(p, fz, 0.5), 0.075);
  EXPECT_NEAR(slip_stiffness(p, fz, 0.5), fz * p.table->d[0], 1e-4 * fz * p.table->d[0]);  // kept by Pacejka's (as above, d0 + c2 h)
  // The adhesion limit of the low-speed model: peak / C_kappa.
  EXPECT_NEAR(adhesion_slip(p, fz, 0.5), 0.5 * fz / (fz * p.table->d[0]), 1e-4 * 0.5 / p.table->d[0]);
  // Lateral: the same table as mu_y(alpha), alpha in rad; combined on the friction ellipse.
  LateralParams l;
  l.model = Model::Table;
  l.table = std::make_shared<const MuTable>(make_table({0.0, 0.05, 0.1, 0.2, 0.5}, {0.0, 0.6, 0.95, 1.0, 0.9}));
  EXPECT_DOUBLE_EQ(lateral_curve(l, -0.1, fz, 1.0), -0.95 * fz);
  EXPECT_DOUBLE_EQ(lateral_peak_force(l, fz, 0.7), 0.7 * fz);
  EXPECT_DOUBLE_EQ(lateral_peak_slip(l, fz, 1.0), 0.2);
  CombinedParams cp;
  p.similarity = Similarity::Linear;
  const CombinedPeaks pk = combined_peaks(p, l);
  EXPECT_DOUBLE_EQ(pk.s0, 0.15);
  EXPECT_DOUBLE_EQ(pk.a0, 0.2);
  const PlanarForces pure = combined_forces(p, l, cp, pk, 0.1, 0.0, fz, 1.0);
  EXPECT_DOUBLE_EQ(pure.fx, fx(p, 0.1, fz, 1.0));
  EXPECT_DOUBLE_EQ(pure.fy, 0.0);
  const PlanarForces both = combined_forces(p, l, cp, pk, 0.15, 0.2, fz, 1.0);  // at both peaks: rho = sqrt 2
  EXPECT_LT(std::hypot(both.fx, both.fy), 1.0 * fz + 1e-9);
}

TEST(MuTable, MatchesTheIndependentPythonImplementation) {
  // Tables of several shapes, dense points in and beyond them: the C++ value and slope
  // against tests/tire/table_reference.py (Fritsch-Carlson from the paper's formulas).
  const std::string csv = ::testing::TempDir() + "table_points.csv";
  FILE* f = std::fopen(csv.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.005, 0.2), val(0.0, 1.5);
  int rows = 0;
  auto write_table = [&](const std::vector<double>& x, const std::vector<double>& y) {
    const MuTable t = make_table(x, y);
    std::fprintf(f, "table");
    for (double v : x) std::fprintf(f, ",%.17g", v);
    std::fprintf(f, "\nmu");
    for (double v : y) std::fprintf(f, ",%.17g", v);
    std::fprintf(f, "\n");
    for (int k = -50; k <= 650; ++k) {
      const double xs = x.back() * k / 600.0;
      std::fprintf(f, "point,%.17g,%.17g,%.17g\n", xs, table_value(t, xs), table_slope(t, xs));
      ++rows;
    }
  };
  write_table({0.0, 0.02, 0.05, 0.1, 0.15, 0.3, 0.6, 1.0}, {0.0, 0.35, 0.72, 0.95, 1.0, 0.93, 0.85, 0.8});
  write_table({0.0, 0.5, 1.0}, {0.0, 1.0, 0.7});
  write_table({0.0, 0.1, 0.2, 0.3}, {0.0, 0.5, 0.5, 0.9});  // a flat run
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<double> x{0.0}, y{0.0};
    for (int i = 1; i < 4 + 3 * trial; ++i) x.push_back(x.back() + step(rng)), y.push_back(val(rng));
    write_table(x, y);
  }
  std::fclose(f);
  const tl::test::PythonRun ref = tl::test::run_python(std::string(TL_SOURCE_DIR) + "/tests/tire/table_reference.py", csv);
  std::remove(csv.c_str());
  std::printf("%s", ref.output.c_str());
  EXPECT_EQ(ref.status, 0) << ref.output;
  EXPECT_NE(ref.output.find("rows=" + std::to_string(rows)), std::string::npos) << ref.output;
}

// ---------------------------------------------------------------------------------
// The scenario keys: tire: {model: table, slip: [...], mu: [...]}
// ---------------------------------------------------------------------------------

std::string scenario(const std::string& tire) {
  return "name: t\nvehicle:\n  mass: 400\n  wheel_inertia: 1.3\n  wheel_radius: 0.3\ntire: " + tire +
         "\nroad:\n  mu: 0.8\ninitial:\n  speed: 24\ndriver:\n  brake_torque: [[0, 0], [1.0, 2500]]\nsim:\n  duration: 2.0\n";
}

// The message of the ScenarioError that loading `text` throws ("" if none).
std::string error_of(const std::string& text, const std::vector<Override>& ov = {}) { return test::load_error(text, ov); }

TEST(MuTableScenario, LoadsATableAndBuildsItsCurve) {
  const Scenario sc = load_scenario_text(scenario("{model: table, slip: [0, 0.05, 0.15, 1], mu: [0, 0.7, 1.0, 0.8], mu0: 1.0}"), "s.yaml");
  ASSERT_EQ(sc.tire.lon.model, Model::Table);
  ASSERT_TRUE(sc.tire.lon.table);
  EXPECT_DOUBLE_EQ(nominal_force(sc.tire.lon, 0.15, 1000.0), 1000.0);
  EXPECT_DOUBLE_EQ(peak_slip(sc.tire.lon, 1000.0, 0.8), 0.15);
  // The controller's model reads the same table (with eq. 10).
  ASSERT_TRUE(sc.controller.smc.model.tire.table);
  EXPECT_DOUBLE_EQ(nominal_force(sc.controller.smc.model.tire, 0.05, 1000.0), 700.0);
}

TEST(MuTableScenario, RefusesABadTableWithFileLineColumn) {
  struct Case {
    const char* tire;
    const char* where;
    const char* what;
  } cases[] = {
      {"{model: table, slip: [0, 0.1, 1], mu: [0, 1, 0.9]}", "", ""},  // good
      {"{model: table, mu: [0, 1, 0.9]}", "s.yaml:6:7", "missing required key 'slip' in 'tire'"},
      {"{model: table, slip: 0.1, mu: [0, 1, 0.9]}", "s.yaml:6:28", "'tire.slip' must be a list of numbers"},
      {"{model: table, slip: [0, 1], mu: [0, 1]}", "s.yaml:6:28", "'tire.slip' has 2 values (expected a list of at least 3 numbers in [0, 1], strictly increasing from 0)"},
      {"{model: table, slip: [0.01, 0.1, 1], mu: [0, 1, 0.9]}", "s.yaml:6:29", "'tire.slip[0]' must be 0, got 0.01"},
      {"{model: table, slip: [0, 0.2, 0.1], mu: [0, 1, 0.9]}", "s.yaml:6:37", "'tire.slip[2]' must be greater than the value before it, got 0.1 after 0.2"},
      {"{model: table, slip: [0, 0.1, 0.1], mu: [0, 1, 0.9]}", "s.yaml:6:37", "'tire.slip[2]' must be greater than the value before it"},
      {"{model: table, slip: [0, 0.1, 1.5], mu: [0, 1, 0.9]}", "s.yaml:6:37", "'tire.slip[2]' must lie in [0, 1], got 1.5"},
      {"{model: table, slip: [0, 0.1, 1], mu: [0, -1, 0.9]}", "s.yaml:6:49", "'tire.mu[1]' must lie in [0, 10], got -1"},
      {"{model: table, slip: [0, 0.1, 1], mu: [0, x, 0.9]}", "s.yaml:6:49", "'tire.mu[1]' must be a finite number, got 'x'"},
      {"{model: table, slip: [0, 0.1, 1], mu: [0, 1, 0.9, 0.8]}", "s.yaml:6:45", "'tire.mu' has 4 values and 'tire.slip' 3 (expected one mu for each point)"},
      {"{model: table, slip: [0, 0.1, 1], mu: [0.1, 1, 0.9]}", "s.yaml:6:45", "'tire.mu' must start at 0"},
      {"{model: table, slip: [0, 0.1, 1], mu: [0, 0, 0]}", "s.yaml:6:45", "'tire.mu' must have a value > 0"},
      {"{model: table, slip: [0, 0.1, 1], mu: [0, 1, 0.9], B: 10}", "s.yaml:6:61", "'tire.B' belongs to model magic_formula"},
      {"{model: magic_formula, B: 10, C: 1.9, D: 1, E: 0.97, slip: [0, 0.1, 1]}", "s.yaml:6:66", "'tire.slip' belongs to model table"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(scenario(c.tire));
    if (!*c.where) {
      EXPECT_EQ(e, "") << c.tire;
      continue;
    }
    EXPECT_EQ(e.rfind(c.where, 0), 0u) << c.tire << "\n" << e;
    EXPECT_NE(e.find(c.what), std::string::npos) << c.tire << "\n" << e;
  }
}

TEST(MuTableScenario, TheCarTakesALateralTable) {
  const std::string car = R"(name: t
vehicle: {model: car, preset: sedan}
tire:
  model: table
  slip: [0, 0.05, 0.15, 1]
  mu: [0, 0.7, 1.0, 0.8]
  lateral: {model: table, slip_angle: [0, 0.05, 0.15, 0.5], mu: [0, 0.6, 0.95, 0.85]}
road: {mu: 1.0}
initial: {speed_kmh: 100}
driver: {brake_pedal: 0.0}
sim: {duration: 1.0}
)";
  const Scenario sc = load_scenario_text(car, "s.yaml");
  ASSERT_TRUE(sc.tire.lat.table);
  EXPECT_DOUBLE_EQ(lateral_curve(sc.tire.lat, 0.15, 1000.0, 1.0), 950.0);
  std::string bad = car;
  bad.replace(bad.find("0.5]"), 3, "2.0");
  const std::string e = error_of(bad);
  EXPECT_NE(e.find("s.yaml:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("'tire.lateral.slip_angle[3]' must lie in [0, 1.5708], got 2.0"), std::string::npos) << e;
}

}  // namespace
}  // namespace tl::tire
