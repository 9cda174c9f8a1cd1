// tire.model: tir: the scenario keys, a malformed .tir reported at its own
// FILE:LINE:COL, the quarter car's force element equal to the MF 6.1 evaluator,
// and the controller's fitted curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <bit>
#include <memory>
#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "tractionlab/plant/force_element.hpp"
#include "tractionlab/plant/quarter_car.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/mf61.hpp"

namespace tl {
namespace {

// A double's bits, for the bit-for-bit comparisons.
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

const std::string kTir = std::string(TL_SOURCE_DIR) + "/scenarios/tires/MagicFormula61_Parameters.tir";

// A quarter-car scenario in `dir` naming the .tir file `file` (relative to the scenario).
std::string scenario_text(const std::string& file, const std::string& extra = "") {
  return "name: q\n"
         "vehicle: {mass: 688, wheel_inertia: 1.5, wheel_radius: 0.38}\n"
         "tire: {model: tir, file: " + file + extra + "}\n"
         "road: {mu: 0.8}\ninitial: {speed: 20}\ndriver: {brake_torque: 0}\nsim: {duration: 1}\n";
}

std::string error_of(const std::string& text, const std::string& file) {
  try {
    load_scenario_text(text, file);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(TirTire, LoadsWithItsKeys) {
  const std::string file = std::string(TL_SOURCE_DIR) + "/scenarios/paper/q.yaml";
  const Scenario sc = load_scenario_text(scenario_text("../tires/MagicFormula61_Parameters.tir",
                                                       ", pressure: 240000, road_friction: pacejka, relaxation_length: 0.2"), file);
  ASSERT_TRUE(sc.tire.is_tir());
  ASSERT_TRUE(sc.tire.tir);
  EXPECT_EQ(sc.tire.tir->version, tire::MfVersion::MF61);
  EXPECT_DOUBLE_EQ(sc.tire.tir->p.FNOMIN, 6752.0);
  EXPECT_DOUBLE_EQ(*sc.tire.tir_pressure, 240000.0);
  EXPECT_EQ(sc.tire.road_friction, tire::RoadFriction::SimilarityPacejka);
  EXPECT_DOUBLE_EQ(sc.tire.transient.relaxation_length, 0.2);
  EXPECT_FALSE(sc.tire.tir->defaulted.empty());  // LMUV, LCZ: listed in summary.json
  // Defaults: scaling, the file's pressure.
  const Scenario d = load_scenario_text(scenario_text("../tires/MagicFormula61_Parameters.tir"), file);
  EXPECT_EQ(d.tire.road_friction, tire::RoadFriction::ScalingFactors);
  EXPECT_FALSE(d.tire.tir_pressure.has_value());
  // The keys of the other models are refused, and these for them.
  EXPECT_NE(error_of(scenario_text("../tires/MagicFormula61_Parameters.tir", ", B: 10"), file).find("belongs to model magic_formula"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text("../tires/MagicFormula61_Parameters.tir", ", similarity: linear"), file).find("belongs to"),
            std::string::npos);
  const std::string mf = "name: q\nvehicle: {mass: 400, wheel_inertia: 1.3, wheel_radius: 0.3}\n"
                         "tire: {model: magic_formula, B: 10, C: 1.9, D: 1, E: 0.97, file: x.tir}\n"
                         "road: {mu: 0.8}\ninitial: {speed: 20}\ndriver: {brake_torque: 0}\nsim: {duration: 1}\n";
  EXPECT_NE(error_of(mf, "q.yaml").find("'tire.file' belongs to model tir"), std::string::npos) << error_of(mf, "q.yaml");
  // A missing file, a missing key.
  EXPECT_NE(error_of(scenario_text("nope.tir"), file).find("nope.tir:1:1: cannot open the file"), std::string::npos);
  const std::string nofile = "name: q\nvehicle: {mass: 688, wheel_inertia: 1.5, wheel_radius: 0.38}\ntire: {model: tir}\n"
                             "road: {mu: 0.8}\ninitial: {speed: 20}\ndriver: {brake_torque: 0}\nsim: {duration: 1}\n";
  EXPECT_NE(error_of(nofile, file).find("missing required key 'file'"), std::string::npos) << error_of(nofile, file);
}

TEST(TirTire, AMalformedFileReportsItsOwnLineAndColumn) {
  const auto dir = std::filesystem::temp_directory_path() / ("tl-tir-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ifstream in(kTir, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("PDX1");
    ASSERT_NE(at, std::string::npos);
    const auto eq = text.find('=', at);
    text.replace(eq + 1, text.find('$', eq) - eq - 1, "    1.1x32         ");
    std::ofstream(dir / "bad.tir", std::ios::binary) << text;
  }
  const std::string msg = error_of(scenario_text("bad.tir"), (dir / "s.yaml").string());
  std::filesystem::remove_all(dir);
  // FILE:LINE:COL of the .tir (PDX1 is on line 153 of the file).
  EXPECT_NE(msg.find((dir / "bad.tir").string() + ":153:"), std::string::npos) << msg;
}

TEST(TirTire, QuarterCarForceIsTheMf61Force) {
  const std::string file = std::string(TL_SOURCE_DIR) + "/scenarios/paper/q.yaml";
  for (const char* rf : {"scaling", "linear", "pacejka"}) {
    const Scenario sc = load_scenario_text(
        scenario_text("../tires/MagicFormula61_Parameters.tir", std::string(", road_friction: ") + rf), file);
    const QuarterCarParams p = quarter_car_params(sc);
    ASSERT_TRUE(p.tir);
    for (double s : {-0.3, -0.05, 0.0, 0.02, 0.1, 0.15, 0.5, 1.0}) {
      const double v = 20.0, fz = 6000.0, mu = 0.7;
      const double omega = (1.0 - s) * v / p.radius;  // braking s >= 0: r w = (1 - s) v
      const double vw = p.radius * omega, v_ref = std::max(v, vw);
      ContactState cs;
      cs.transient.slip = (v - vw) / v_ref;  // the steady transient slip: advance() leaves it
      const ContactForces f = force_element(p, cs, v, omega, fz, mu, 0.0, 0.0, 0.001);
      tire::MfInput in;
      in.fz = fz;
      in.kappa = tire::kappa_from_slip(cs.transient.slip);
      in.vx = v;
      tire::MfOptions o;
      o.low_speed = false;
      o.friction = sc.tire.road_friction;
      o.mu_ratio = mu / sc.tire.lon.mu0;
      EXPECT_DOUBLE_EQ(f.fx, tire::evaluate(*sc.tire.tir, in, o).fx) << rf << " s " << s;
      if (s > 0.0) {
        EXPECT_LT(f.fx, 0.0);  // braking slip: a retarding force
      }
    }
  }
}

// The quarter car's memo of the .tir load terms (ContactState::mf_memo, tire::MfLoadMemo)
// carried from call to call gives the same bits as a fresh memo and as no memo, while the
// load, the pressure, the road friction, the direction of travel, the options and the
// file change between calls (each case repeated, so the memo is both reused and refilled).
TEST(TirTire, QuarterCarMemoIsTheUnmemoisedForceBitForBit) {
  const std::string file = std::string(TL_SOURCE_DIR) + "/scenarios/paper/q.yaml";
  const Scenario sc = load_scenario_text(scenario_text("../tires/MagicFormula61_Parameters.tir"), file);
  QuarterCarParams p = quarter_car_params(sc);
  ASSERT_TRUE(p.tir);
  // A second file object with the same text but one parameter changed (another address).
  auto other = std::make_shared<tire::TirFile>(*p.tir);
  other->p.PKX1 *= 1.1;
  other->p.PDX1 *= 0.95;
  const std::shared_ptr<const tire::TirFile> files[2] = {p.tir, other};
  ContactState carried, fresh;
  tire::MfLoadMemo memo;
  std::uint64_t lcg = 12345;
  auto pick = [&lcg](int n) {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((lcg >> 33) % static_cast<std::uint64_t>(n));
  };
  const double loads[] = {6749.280000000001, 6749.280000000002, 3000.0, 0.0, 25000.0};
  const double pressures[] = {0.0, 2.2e5, 2.6e5};
  const double mus[] = {0.8, 0.5, 1.1, 0.0};
  const double speeds[] = {20.0, -7.0, 0.5, 0.0, 1e-3};
  const tire::RoadFriction methods[] = {tire::RoadFriction::ScalingFactors, tire::RoadFriction::SimilarityLinear,
                                        tire::RoadFriction::SimilarityPacejka};
  int n = 0;
  for (int i = 0; i < 6000; ++i) {
    // Change one input in four calls on average, each of them by turns.
    if (pick(4) == 0) {
      switch (pick(8)) {
        case 0: p.tir = files[pick(2)]; break;
        case 1: p.tir_pressure = pressures[pick(3)]; break;
        case 2: p.mf.friction = methods[pick(3)]; break;
        case 3: p.mf.clamp_inputs = !p.mf.clamp_inputs; break;
        case 4: p.mf.limit_curvature = !p.mf.limit_curvature; break;
        case 5: p.mf.use_alpha_star = !p.mf.use_alpha_star; break;
        case 6: p.mf.low_speed = !p.mf.low_speed; break;
        default: break;
      }
    }
    const double fz = loads[pick(5)], mu = mus[pick(4)], v = speeds[pick(5)];
    const double s = -1.2 + 0.3 * pick(10);  // -1.2 .. 1.5: past KPUMIN and KPUMAX
    const tire::MfLongitudinal a = tir_fx(p, s, fz, v, mu, memo);
    const tire::MfLongitudinal b = tir_fx(p, s, fz, v, mu);
    ASSERT_EQ(bits(a.fx), bits(b.fx)) << i << " fz " << fz << " s " << s << " v " << v << " mu " << mu;
    ASSERT_EQ(bits(a.mux), bits(b.mux)) << i;
    ASSERT_EQ(bits(a.kxk), bits(b.kxk)) << i;
    // The whole element (the low-speed path reads mu_x and K_xk at zero slip too).
    const double omega = (1.0 - 0.1 * pick(12)) * v / p.radius, brake = 300.0 * pick(3);
    fresh = carried;
    fresh.mf_memo = tire::MfLoadMemo{};
    const ContactForces fa = force_element(p, carried, v, omega, fz, mu, brake, 0.0, 0.001);
    const ContactForces fb = force_element(p, fresh, v, omega, fz, mu, brake, 0.0, 0.001);
    ASSERT_EQ(bits(fa.fx), bits(fb.fx)) << i;
    ASSERT_EQ(bits(fa.torque_other), bits(fb.torque_other)) << i;
    ASSERT_EQ(bits(fa.brake), bits(fb.brake)) << i;
    ASSERT_EQ(bits(carried.transient.slip), bits(fresh.transient.slip)) << i;
    ASSERT_EQ(bits(carried.transient.force_slip), bits(fresh.transient.force_slip)) << i;
    ASSERT_EQ(carried.wheel_held, fresh.wheel_held) << i;
    if (!std::isfinite(carried.transient.slip)) carried = ContactState{};  // keep the state in range
    ++n;
  }
  EXPECT_EQ(n, 6000);
}

TEST(TirTire, TheControllersCurveIsTheFitOfTheFile) {
  const std::string file = std::string(TL_SOURCE_DIR) + "/scenarios/paper/q.yaml";
  const Scenario sc = load_scenario_text(scenario_text("../tires/MagicFormula61_Parameters.tir"), file);
  const auto& m = sc.controller.smc.model.tire;
  EXPECT_EQ(m.model, tire::Model::Direct);
  const double fz = 688 * 9.81;
  tire::MfOptions o;
  o.low_speed = false;
  auto F = [&](double s) {
    tire::MfInput in;
    in.fz = fz;
    in.kappa = -s;
    in.vx = 20;
    return -tire::evaluate(*sc.tire.tir, in, o).fx;
  };
  double peak = 0.0;
  for (int i = 1; i <= 1000; ++i) peak = std::max(peak, F(0.001 * i));
  // D the peak; the whole braking curve close to the file's (the fit's largest error
  // is past the peak: C is identified from the ratio at s = 1 as if it were the asymptote).
  EXPECT_NEAR(m.direct.D, peak / fz, 1e-4);
  double worst = 0.0;
  for (int i = 0; i <= 100; ++i) worst = std::max(worst, std::abs(tire::nominal_force(m, 0.01 * i, fz) - F(0.01 * i)));
  std::printf("fit B %.4f C %.4f D %.4f E %.4f: largest error %.4f of the peak\n", m.direct.B, m.direct.C, m.direct.D,
              m.direct.E, worst / peak);
  EXPECT_LT(worst, 0.08 * peak);
  for (int i = 0; i <= 5; ++i) EXPECT_NEAR(tire::nominal_force(m, 0.01 * i, fz), F(0.01 * i), 0.03 * peak) << 0.01 * i;
  EXPECT_LE(m.direct.E, 1.0);
}

}  // namespace
}  // namespace tl
