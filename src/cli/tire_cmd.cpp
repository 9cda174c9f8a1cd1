// tractionlab tire: evaluate a tire alone and write its curves (docs/tire-mf61.md,
// "The tire command").
//   tractionlab tire FILE.tir|SCENARIO.yaml [--set k=v ...] --points IN.csv --out OUT.csv
//   tractionlab tire FILE.tir|SCENARIO.yaml [--set k=v ...] --plot DIR
// The tire is a .tir file (evaluated with the low-speed reductions and the input
// clamping off, at the file's own road, mu = mu0 unless a row says otherwise), or the
// tire: section of a scenario of any model (magic_formula, pacejka89, tir) with the
// scenario's road-friction method, similarity and mu0. Inputs and outputs in ISO-W:
// kappa positive driving, alpha with tan(alpha) = V_sy / |V_cx| (the MF 6.1's sign).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "options.hpp"
#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/report/gnuplot.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/lateral.hpp"
#include "tractionlab/tire/magic_formula.hpp"
#include "tractionlab/tire/mf61.hpp"
#include "tractionlab/tire/tir.hpp"

namespace fs = std::filesystem;

namespace tl::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGravity = 9.81;  // m/s^2, the nominal load of a scenario's tire

// The tire under test: a .tir file, or a scenario's tire: section.
struct TireUnderTest {
  std::string name;        // the file name, for titles
  bool tir = false;        // evaluated by tire::evaluate (MF 6.1)
  bool lateral = false;    // has a lateral curve (a .tir, or a car's tire)
  std::shared_ptr<const tire::TirFile> file;
  TireSpec spec;           // a scenario's section (the lon, lat, combined keys)
  double pressure = 0.0;   // Pa; 0: the file's INFLPRES
  double mu0 = 1.0;        // the friction the coefficients describe
  double mu_road = 0.5;    // the scenario's road at t = 0, x = 0 (a .tir file alone: 0.5 mu0, to show the methods apart)
  double fz_nom = 0.0;     // N: FNOMIN, or the scenario's static load per wheel
  double vx = 20.0;        // m/s: LONGVL (a .tir) or the scenario's initial speed
  tire::RoadFriction friction = tire::RoadFriction::ScalingFactors;
};

struct Row {
  double fz = 0.0, kappa = 0.0, alpha = 0.0, gamma = 0.0, vx = 0.0, pressure = 0.0, mu = 0.0;
};

struct Eval {
  double fx = kNaN, fy = kNaN, mz = kNaN, mx = kNaN, my = kNaN, mux = kNaN, muy = kNaN, kxk = kNaN, kya = kNaN,
         rl = kNaN;
};

// The paper's slip s (positive braking) of an ISO kappa (positive driving): the
// inverse of tire::kappa_from_slip.
double slip_of_kappa(double kappa) { return kappa <= 0.0 ? -kappa : -kappa / (1.0 + kappa); }

// How the road friction enters: the .tir's three methods; a coefficient set's two
// similarities (ScalingFactors is not one of them and maps to its own similarity).
Eval evaluate(const TireUnderTest& t, const Row& r, tire::RoadFriction friction) {
  Eval e;
  if (t.tir) {
    tire::MfInput in;
    in.fz = r.fz;
    in.kappa = r.kappa;
    in.alpha = r.alpha;
    in.gamma = r.gamma;
    in.vx = r.vx;
    in.pressure = r.pressure;
    tire::MfOptions o;
    o.low_speed = false;
    o.clamp_inputs = false;
    o.friction = friction;
    o.mu_ratio = r.mu / t.mu0;
    const tire::MfOutput m = tire::evaluate(*t.file, in, o);
    e = {m.fx, m.fy, m.mz, m.mx, m.my, m.mux, m.muy, m.kxk, m.kya, m.loaded_radius};
    return e;
  }
  tire::LongitudinalParams lon = t.spec.lon;
  tire::LateralParams lat = t.spec.lat;
  if (friction == tire::RoadFriction::SimilarityLinear) lon.similarity = lat.similarity = tire::Similarity::Linear;
  if (friction == tire::RoadFriction::SimilarityPacejka) lon.similarity = lat.similarity = tire::Similarity::Pacejka;
  const double s = slip_of_kappa(r.kappa);
  const double alpha = -r.alpha;  // lateral.hpp's slip angle is the opposite sign of ISO-W's
  if (!(r.fz > 0.0)) {
    e.fx = 0.0;
    e.fy = t.lateral ? 0.0 : kNaN;
    return e;
  }
  e.mux = tire::peak_force(lon, r.fz, r.mu) / r.fz;
  e.kxk = tire::slip_stiffness(lon, r.fz, r.mu);  // d fx / d kappa = dF/ds at 0 (s = -kappa)
  if (t.lateral) {
    const tire::PlanarForces f = tire::combined_forces(lon, lat, t.spec.combined, s, alpha, r.fz, r.mu, r.gamma);
    e.fx = f.fx;
    e.fy = f.fy;
    e.muy = tire::lateral_peak_force(lat, r.fz, r.mu, r.gamma) / r.fz;
    e.kya = -tire::cornering_stiffness(lat, r.fz, r.mu);  // per ISO-W radian: the sign of alpha flips
  } else {
    e.fx = tire::fx(lon, s, r.fz, r.mu);
  }
  return e;
}

// ---------------------------------------------------------------------------------
// Loading the tire
// ---------------------------------------------------------------------------------

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return tail == suffix;
}

TireUnderTest load_tire(const std::string& file, const std::vector<Override>& overrides) {
  TireUnderTest t;
  t.name = fs::path(file).filename().string();
  if (ends_with(file, ".tir")) {
    if (!overrides.empty()) throw InputError("--set applies to a scenario, not to a .tir file");
    t.file = std::make_shared<const tire::TirFile>(tire::read_tir(file));  // TirError: FILE:LINE:COL
    t.tir = t.lateral = true;
    t.fz_nom = t.file->p.FNOMIN;
    t.vx = t.file->p.LONGVL > 0.0 ? t.file->p.LONGVL : 20.0;
    return t;
  }
  const Scenario sc = load_scenario(file, overrides);
  t.name = sc.name;
  t.spec = sc.tire;
  t.tir = sc.tire.is_tir();
  t.file = sc.tire.tir;
  t.lateral = t.tir || sc.car();
  t.pressure = sc.tire.tir_pressure.value_or(0.0);
  t.mu0 = sc.tire.lon.mu0;
  t.mu_road = sc.road.mu(0.0, 0.0, 0.0);
  t.friction = sc.tire.road_friction;
  if (!t.tir) t.friction = sc.tire.lon.similarity == tire::Similarity::Pacejka ? tire::RoadFriction::SimilarityPacejka
                                                                               : tire::RoadFriction::SimilarityLinear;
  t.fz_nom = t.tir ? t.file->p.FNOMIN : sc.vehicle.mass * kGravity / (sc.car() ? 4.0 : 1.0);
  t.vx = sc.initial_speed > 0.0 ? sc.initial_speed : 20.0;
  return t;
}

// ---------------------------------------------------------------------------------
// --points: one row in, one row out
// ---------------------------------------------------------------------------------

[[noreturn]] void fail_at(const std::string& file, int line, int col, const std::string& what) {
  throw ScenarioError(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// The fields of a CSV line and the 1-based byte column each starts at (no quoting: numbers only).
std::vector<std::pair<std::string, int>> split(const std::string& line) {
  std::vector<std::pair<std::string, int>> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string raw = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t lead = raw.find_first_not_of(" \t");
    out.push_back({trim(raw), static_cast<int>(start + (lead == std::string::npos ? 0 : lead)) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

const char* const kColumns[] = {"fz", "kappa", "alpha", "gamma", "vx", "pressure", "mu"};

std::vector<Row> read_points(const std::string& path, const TireUnderTest& t) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read --points file '" + path + "'");
  std::string line;
  int lineno = 0;
  std::vector<int> index;  // column of each field in kColumns
  std::vector<Row> rows;
  constexpr std::size_t kMaxRows = 10'000'000, kMaxLine = 4096;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.size() > kMaxLine) fail_at(path, lineno, 1, "line longer than 4096 bytes (expected a CSV row of numbers)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto fields = split(line);
    if (index.empty()) {
      bool seen[7] = {};
      for (const auto& [name, col] : fields) {
        std::string low = name;
        std::transform(low.begin(), low.end(), low.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        int k = -1;
        for (int i = 0; i < 7; ++i)
          if (low == kColumns[i]) k = i;
        if (k < 0) fail_at(path, lineno, col, "unknown column '" + name + "' (expected fz, kappa, alpha, gamma, vx, pressure, mu)");
        if (seen[k]) fail_at(path, lineno, col, "column '" + name + "' twice (expected each column once)");
        seen[k] = true;
        index.push_back(k);
      }
      if (!seen[0]) fail_at(path, lineno, 1, "no column fz (expected a header naming fz and any of kappa, alpha, gamma, vx, pressure, mu)");
      continue;
    }
    if (fields.size() != index.size())
      fail_at(path, lineno, 1, std::to_string(fields.size()) + " fields (expected " + std::to_string(index.size()) + ", as the header)");
    if (rows.size() >= kMaxRows) fail_at(path, lineno, 1, "more than 10000000 rows (expected fewer)");
    Row r;
    r.vx = t.vx;
    r.pressure = t.pressure;
    r.mu = t.mu0;
    double* slot[7] = {&r.fz, &r.kappa, &r.alpha, &r.gamma, &r.vx, &r.pressure, &r.mu};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const auto& [text, col] = fields[i];
      double v = 0.0;
      const char* b = text.data();
      const char* e = b + text.size();
      const auto res = std::from_chars(b, e, v);
      if (text.empty() || res.ec != std::errc() || res.ptr != e || !std::isfinite(v))
        fail_at(path, lineno, col, "'" + text + "' is not a number (expected a finite decimal number for " + kColumns[index[i]] + ")");
      const int k = index[i];
      if (k == 0 && v < 0.0) fail_at(path, lineno, col, "fz = " + text + " (expected >= 0 N)");
      if (k == 1 && !(v >= -1.0)) fail_at(path, lineno, col, "kappa = " + text + " (expected >= -1: -1 is a locked wheel)");
      if ((k == 2 || k == 3) && std::abs(v) >= 1.5) fail_at(path, lineno, col, std::string(kColumns[k]) + " = " + text + " (expected |angle| < 1.5 rad)");
      if (k == 5 && v < 0.0) fail_at(path, lineno, col, "pressure = " + text + " (expected >= 0 Pa; 0: the file's INFLPRES)");
      if (k == 6 && !(v > 0.0)) fail_at(path, lineno, col, "mu = " + text + " (expected > 0)");
      *slot[k] = v;
    }
    rows.push_back(r);
  }
  if (in.bad()) throw InputError("cannot read --points file '" + path + "'");
  if (index.empty()) fail_at(path, std::max(lineno, 1), 1, "no header (expected a header naming fz and any of kappa, alpha, gamma, vx, pressure, mu)");
  return rows;
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string points_csv(const TireUnderTest& t, const std::vector<Row>& rows) {
  std::string out = "fz,kappa,alpha,gamma,vx,pressure,mu,Fx,Fy,Mz,Mx,My,mux,muy,Kxk,Kya,Rl\n";
  for (const Row& r : rows) {
    const Eval e = evaluate(t, r, t.friction);
    for (double v : {r.fz, r.kappa, r.alpha, r.gamma, r.vx, r.pressure, r.mu, e.fx, e.fy, e.mz, e.mx, e.my, e.mux, e.muy,
                     e.kxk, e.kya})
      out += num(v) + ",";
    out += num(e.rl) + "\n";
  }
  return out;
}

// ---------------------------------------------------------------------------------
// --plot: the curves users look at
// ---------------------------------------------------------------------------------

struct Curve {
  std::string file, title, xlabel, ylabel;
  std::vector<std::string> columns;    // after the x column
  std::vector<std::vector<double>> rows;  // x, then one value per column
};

std::string curve_csv(const Curve& c, const std::string& xname) {
  std::string out = xname;
  for (const auto& col : c.columns) out += "," + col;
  out += "\n";
  for (const auto& r : c.rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i) out += ',';
      out += num(r[i]);
    }
    out += "\n";
  }
  return out;
}

const char* friction_name(tire::RoadFriction f) {
  switch (f) {
    case tire::RoadFriction::ScalingFactors: return "scaling";
    case tire::RoadFriction::SimilarityLinear: return "linear";
    case tire::RoadFriction::SimilarityPacejka: return "pacejka";
  }
  return "?";
}

std::string fmt(double v, int digits = 4) {
  if (std::isnan(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

int cmd_plot(const TireUnderTest& t, const std::string& dir) {
  const double loads[] = {0.5, 0.75, 1.0, 1.25, 1.5};
  const double deg = std::acos(-1.0) / 180.0;
  Row base;
  base.vx = t.vx;
  base.pressure = t.pressure;
  base.mu = t.mu0;
  std::vector<Curve> curves;
  const auto load_cols = [&] {
    std::vector<std::string> c;
    for (double l : loads) c.push_back("Fz=" + fmt(l * t.fz_nom) + "N");
    return c;
  };
  // Peaks for tire.md: per load, the largest |F_x| over kappa and |F_y| over alpha.
  struct Peak {
    double fx = 0, kappa = 0, fy = 0, alpha = 0, kxk = kNaN, kya = kNaN;
  };
  std::vector<Peak> peaks(std::size(loads));
  {
    Curve c{"fx_kappa", "F_x(kappa), alpha = 0", "kappa [1] (positive driving)", "F_x [N]", load_cols(), {}};
    for (int i = -100; i <= 100; ++i) {
      const double kappa = 0.005 * i;
      std::vector<double> r{kappa};
      for (std::size_t l = 0; l < std::size(loads); ++l) {
        Row in = base;
        in.fz = loads[l] * t.fz_nom;
        in.kappa = kappa;
        const Eval e = evaluate(t, in, t.friction);
        r.push_back(e.fx);
        if (std::abs(e.fx) > std::abs(peaks[l].fx)) peaks[l].fx = e.fx, peaks[l].kappa = kappa;
        if (i == 0) peaks[l].kxk = e.kxk, peaks[l].kya = e.kya;
      }
      c.rows.push_back(r);
    }
    curves.push_back(c);
  }
  if (t.lateral) {
    Curve fy{"fy_alpha", "F_y(alpha), kappa = 0", "alpha [deg] (ISO-W)", "F_y [N]", load_cols(), {}};
    Curve mz{"mz_alpha", "M_z(alpha), kappa = 0", "alpha [deg] (ISO-W)", "M_z [N m]", load_cols(), {}};
    for (int i = -60; i <= 60; ++i) {
      const double a = 0.25 * i;
      std::vector<double> rf{a}, rm{a};
      for (std::size_t l = 0; l < std::size(loads); ++l) {
        Row in = base;
        in.fz = loads[l] * t.fz_nom;
        in.alpha = a * deg;
        const Eval e = evaluate(t, in, t.friction);
        rf.push_back(e.fy);
        rm.push_back(e.mz);
        if (std::abs(e.fy) > std::abs(peaks[l].fy)) peaks[l].fy = e.fy, peaks[l].alpha = a;
      }
      fy.rows.push_back(rf);
      mz.rows.push_back(rm);
    }
    curves.push_back(fy);
    if (t.tir) curves.push_back(mz);
    // The friction ellipse: F_x against F_y at fixed slip angles, kappa swept.
    const double alphas[] = {1.0, 2.0, 4.0, 8.0};
    Curve el{"ellipse", "Combined slip: F_x-F_y at fixed alpha, kappa -0.5..0.5, F_z nominal", "F_y [N]", "F_x [N]", {}, {}};
    std::string plot;
    std::vector<std::vector<double>> cols;
    for (double a : alphas) {
      std::vector<double> xs, ys;
      for (int i = -100; i <= 100; ++i) {
        Row in = base;
        in.fz = t.fz_nom;
        in.alpha = a * deg;
        in.kappa = 0.005 * i;
        const Eval e = evaluate(t, in, t.friction);
        xs.push_back(e.fy);
        ys.push_back(e.fx);
      }
      cols.push_back(xs);
      cols.push_back(ys);
      el.columns.push_back("Fy_alpha=" + fmt(a) + "deg");
      el.columns.push_back("Fx_alpha=" + fmt(a) + "deg");
    }
    for (int i = 0; i <= 200; ++i) {
      std::vector<double> r{0.005 * (i - 100)};
      for (const auto& col : cols) r.push_back(col[static_cast<std::size_t>(i)]);
      el.rows.push_back(r);
    }
    curves.push_back(el);
  }
  // The curve at the scenario's road friction with each road-friction method.
  std::vector<tire::RoadFriction> methods;
  if (t.tir) methods.push_back(tire::RoadFriction::ScalingFactors);
  methods.push_back(tire::RoadFriction::SimilarityLinear);
  methods.push_back(tire::RoadFriction::SimilarityPacejka);
  {
    Curve c{"road_friction", "F_x(kappa) at mu = " + fmt(t.mu_road) + " (mu0 = " + fmt(t.mu0) + "), F_z nominal",
            "kappa [1] (positive driving)", "F_x [N]", {"mu0"}, {}};
    for (auto m : methods) c.columns.push_back(std::string(friction_name(m)) + "_mu=" + fmt(t.mu_road));
    for (int i = -100; i <= 100; ++i) {
      Row in = base;
      in.fz = t.fz_nom;
      in.kappa = 0.005 * i;
      std::vector<double> r{in.kappa, evaluate(t, in, t.friction).fx};
      in.mu = t.mu_road;
      for (auto m : methods) r.push_back(evaluate(t, in, m).fx);
      c.rows.push_back(r);
    }
    curves.push_back(c);
  }
  // Everything composed before the folder is touched; then the CSVs, tire.md, the PNGs.
  fs::create_directories(dir);
  for (const auto& c : curves)
    io::write_file_atomic((fs::path(dir) / (c.file + ".csv")).string(),
                          curve_csv(c, c.file == "fy_alpha" || c.file == "mz_alpha" ? "alpha_deg" : "kappa"));
  std::ostringstream md;
  md << "# Tire " << t.name << "\n\n"
     << (t.tir ? "MF 6.1 (.tir), low-speed reductions and input clamping off" : "Coefficient set of the scenario")
     << "; road friction: " << friction_name(t.friction) << ", mu0 = " << fmt(t.mu0) << "; v_x = " << fmt(t.vx)
     << " m/s" << (t.pressure > 0.0 ? ", pressure " + fmt(t.pressure) + " Pa" : "") << ".\n\n"
     << "| F_z [N] | peak F_x [N] | at kappa | K_xk [N] | peak F_y [N] | at alpha [deg] | K_ya [N/rad] |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (std::size_t l = 0; l < std::size(loads); ++l) {
    const Peak& p = peaks[l];
    md << "| " << fmt(loads[l] * t.fz_nom) << " | " << fmt(p.fx) << " | " << fmt(p.kappa, 3) << " | " << fmt(p.kxk) << " | "
       << (t.lateral ? fmt(p.fy) : "-") << " | " << (t.lateral ? fmt(p.alpha, 3) : "-") << " | " << fmt(p.kya) << " |\n";
  }
  md << "\nPeaks over the plotted grid (kappa step 0.005, alpha step 0.25 deg). Curves: ";
  for (const auto& c : curves) md << c.file << ".csv ";
  md << "\n";
  std::vector<std::string> pngs;
  if (report::gnuplot_available()) {
    std::ostringstream gp;
    gp << "set datafile separator ','\nset key autotitle columnhead\nset terminal pngcairo noenhanced size 1000,560 "
          "font 'DejaVu Sans,11'\nset grid\nset key outside bottom center horizontal\n";
    for (const auto& c : curves) {
      const std::string csv = report::gp_quote((fs::path(dir) / (c.file + ".csv")).string());
      gp << "set output " << report::gp_quote((fs::path(dir) / (c.file + ".png")).string()) << "\n"
         << "set title " << report::gp_quote(t.name + ": " + c.title) << "\n"
         << "set xlabel " << report::gp_quote(c.xlabel) << "\nset ylabel " << report::gp_quote(c.ylabel) << "\nplot ";
      if (c.file == "ellipse") {
        for (std::size_t k = 0; k < c.columns.size() / 2; ++k)
          gp << (k ? ", " : "") << csv << " u " << 2 * k + 2 << ":" << 2 * k + 3 << " w l lw 2 t "
             << report::gp_quote(c.columns[2 * k + 1].substr(3));
      } else {
        for (std::size_t k = 0; k < c.columns.size(); ++k) gp << (k ? ", " : "") << csv << " u 1:" << k + 2 << " w l lw 2";
      }
      gp << "\n";
      pngs.push_back(c.file + ".png");
    }
    gp << "unset output\n";
    report::run_gnuplot(dir, "tire.gp", gp.str());
    md << "\nFigures: ";
    for (const auto& p : pngs) md << "![" << p << "](" << p << ") ";
    md << "\n";
  } else {
    std::cerr << "warning: gnuplot not found, no figures written (apt-get install gnuplot-nox)\n";
  }
  io::write_file_atomic((fs::path(dir) / "tire.md").string(), md.str());
  return kExitOk;
}

}  // namespace

int tire_main(int argc, char** argv) {
  std::string file, points, out, plot;
  std::vector<Override> overrides;
  try {
    auto into = [](std::string& field) { return [&field](const std::string&, const std::string& v) { field = v; }; };
    OptionParser p(" (expected --points IN.csv --out OUT.csv, --plot DIR, --set)");
    p.value("--points", into(points))
        .value("--out", into(out))
        .value("--plot", into(plot))
        .value("--set", [&](const std::string&, const std::string& v) { overrides.push_back(parse_override(v)); },
               OptionParser::Inline)
        .positional([&](const std::string& s) {
          if (!file.empty()) throw UsageError("more than one tire ('" + file + "', '" + s + "')");
          file = s;
        });
    p.parse(argc, argv, 2);
    if (file.empty()) throw UsageError("missing FILE.tir or SCENARIO.yaml");
    if (points.empty() && plot.empty()) throw UsageError("nothing to do (expected --points IN.csv --out OUT.csv, or --plot DIR)");
    if (!points.empty() && out.empty()) throw UsageError("--points needs --out OUT.csv");
    if (points.empty() && !out.empty()) throw UsageError("--out goes with --points IN.csv");
  } catch (const UsageError& e) {
    std::cerr << "tractionlab tire: " << e.what() << "\n" << usage();
    return kExitBadInput;
  } catch (...) {
    return report_exception("tractionlab tire: ");
  }
  try {
    TireUnderTest t;
    try {
      t = load_tire(file, overrides);
    } catch (const tire::TirError& e) {
      throw ScenarioError(e.what());
    }
    std::string csv;
    if (!points.empty()) csv = points_csv(t, read_points(points, t));  // every row checked before anything is written
    if (!points.empty()) io::write_file_atomic(out, csv);
    if (!plot.empty()) return cmd_plot(t, plot);
    return kExitOk;
  } catch (...) {
    return report_exception("tractionlab tire: ");
  }
}

}  // namespace tl::cli
