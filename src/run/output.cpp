#include "tractionlab/scenario/registry.hpp"
#include "tractionlab/run/output.hpp"

#include "tractionlab/study/adhesion.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace tl {

std::string json_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "null";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, *v);
  return std::string(buf, r.ptr);
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

namespace {

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Ok: return "ok";
    case RunStatus::ExpectationFailed: return "expectation_failed";
    case RunStatus::NonFinite: return "non_finite";
  }
  return "?";
}

std::string fmt(const std::optional<double>& v, int prec = 4) {
  if (!v) return "null";
  std::ostringstream os;
  os << std::setprecision(prec) << *v;
  return os.str();
}

}  // namespace

std::string summary_json(const Scenario& sc, const RunResult& r) {
  std::ostringstream o;
  o << "{\n";
  o << "  \"scenario\": " << json_string(sc.name) << ",\n";
  o << "  \"file\": " << json_string(sc.file) << ",\n";
  o << "  \"plant\": " << json_string(name_of(sc.sim.plant)) << ",\n";
  o << "  \"controller\": " << json_string(name_of(sc.controller.type)) << ",\n";
  if (sc.car()) o << "  \"controller_rear\": " << json_string(name_of(sc.controller_rear.type)) << ",\n";
  o << "  \"status\": " << json_string(status_name(r.status)) << ",\n";
  if (!r.message.empty()) o << "  \"message\": " << json_string(r.message) << ",\n";
  o << "  \"steps\": " << r.steps << ",\n";
  for (const auto& name : metric_names()) {
    auto it = r.metrics.find(name);
    o << "  " << json_string(name) << ": " << json_number(it == r.metrics.end() ? std::nullopt : it->second) << ",\n";
  }
  o << "  \"expectations\": [";
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const auto& c = r.checks[i];
    o << (i ? ",\n" : "\n") << "    {\"metric\": " << json_string(c.bound.metric)
      << ", \"min\": " << json_number(c.bound.min) << ", \"max\": " << json_number(c.bound.max)
      << ", \"value\": " << json_number(c.value) << ", \"pass\": " << (c.pass ? "true" : "false") << "}";
  }
  o << (r.checks.empty() ? "]\n" : "\n  ]\n");
  o << "}\n";
  return o.str();
}

std::string summary_table(const Scenario& sc, const RunResult& r) {
  std::ostringstream o;
  o << sc.name << " (" << name_of(sc.sim.plant) << ", controller " << name_of(sc.controller.type) << "): " << status_name(r.status) << "\n";
  auto row = [&](const char* label, const char* key, const char* unit) {
    auto it = r.metrics.find(key);
    o << "  " << std::left << std::setw(26) << label << std::right << std::setw(10)
      << fmt(it == r.metrics.end() ? std::nullopt : it->second) << " " << unit << "\n";
  };
  row("stopping distance", "stopping_distance_m", "m");
  row("stopping time", "stopping_time_s", "s");
  row("mean deceleration", "mean_decel_mps2", "m/s^2");
  row("MFDD", "mfdd_mps2", "m/s^2");
  row("wheel lock time", "wheel_lock_time_s", "s");
  row("slip RMS error (active)", "slip_rms_error", "");
  row("slip within band", "slip_band_fraction", "");
  row("max slip", "max_slip", "");
  row("final speed", "final_speed_mps", "m/s");
  row("final time", "final_time_s", "s");
  row("mu_hat final", "mu_est_final", "");
  if (!r.message.empty()) o << "  " << r.message << "\n";
  for (const auto& c : r.checks) {
    o << "  expect " << c.bound.metric << " in [" << fmt(c.bound.min) << ", " << fmt(c.bound.max)
      << "]: " << fmt(c.value, 6) << (c.pass ? "  ok" : "  FAILED") << "\n";
  }
  return o.str();
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".part";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << content;
    f.flush();
    if (!f) throw std::runtime_error("error writing " + tmp);
  }
  fs::rename(tmp, path);
}

PendingFile::PendingFile(std::string path) : path_(std::move(path)) {
  buffer_.resize(1 << 16);
  out_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  out_.open(path_ + ".part", std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + path_ + ".part");
}

PendingFile::~PendingFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(path_ + ".part", ec);
  }
}

void PendingFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("error writing " + path_ + ".part");
  out_.close();
  fs::rename(path_ + ".part", path_);
  committed_ = true;
}

DirRun::DirRun(const Scenario& sc, const std::string& dir, bool csv) : dir_(dir) {
  fs::create_directories(dir);
  if (csv) file_ = std::make_unique<PendingFile>((fs::path(dir) / "timeseries.csv").string());
  sim_ = std::make_unique<Simulation>(sc, file_ ? &file_->stream() : nullptr);
}

RunResult DirRun::finish() {
  RunResult r = sim_->result();
  const Scenario& sc = sim_->scenario();
  if (sc.metrics.adhesion_utilisation && r.status != RunStatus::NonFinite) {
    const auto z = r.metrics["z_al"];
    const Adhesion a = peak_adhesion_without_abs(sc, z);
    r.metrics["k_m"] = a.k_m;
    if (z && a.k_m && *a.k_m > 0.0) r.metrics["epsilon"] = *z / *a.k_m;
    r.checks = check_expectations(sc, r.metrics);
    r.status = RunStatus::Ok;
    for (const auto& c : r.checks)
      if (!c.pass) r.status = RunStatus::ExpectationFailed;
  }
  sim_->finish_output();
  if (file_) file_->commit();
  write_file_atomic((fs::path(dir_) / "summary.json").string(), summary_json(sim_->scenario(), r));
  return r;
}

RunResult run_to_dir(const Scenario& sc, const std::string& dir, bool csv) {
  DirRun run(sc, dir, csv);
  run.sim().run();
  return run.finish();
}

std::string comparison_json(const std::vector<ComparedRun>& runs) {
  std::ostringstream o;
  o << "{\n  \"scenario\": " << json_string(runs.front().sc->name) << ",\n  \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i)
    o << (i ? ", " : "") << "{\"label\": " << json_string(runs[i].label) << ", \"dir\": " << json_string(runs[i].subdir)
      << ", \"controller\": " << json_string(name_of(runs[i].sc->controller.type))
      << ", \"status\": " << json_string(status_name(runs[i].result->status)) << "}";
  o << "],\n  \"metrics\": {";
  bool first = true;
  for (const auto& name : metric_names()) {
    o << (first ? "\n" : ",\n") << "    " << json_string(name) << ": {";
    const auto base = runs.back().result->metrics.at(name);
    for (std::size_t i = 0; i < runs.size(); ++i) o << (i ? ", " : "") << json_string(runs[i].label) << ": " << json_number(runs[i].result->metrics.at(name));
    if (runs.size() == 2) {
      const auto a = runs[0].result->metrics.at(name);
      std::optional<double> d;
      if (a && base) d = *a - *base;
      o << ", \"difference\": " << json_number(d);
    }
    o << "}";
    first = false;
  }
  o << "\n  }\n}\n";
  return o.str();
}

std::string comparison_markdown(const std::vector<ComparedRun>& runs, const std::vector<std::string>& plots) {
  const Scenario& sc = *runs.front().sc;
  const ComparedRun& base = runs.back();
  std::ostringstream o;
  o << "# " << sc.name << ":";
  for (std::size_t i = 0; i < runs.size(); ++i) o << (i ? " /" : "") << " " << runs[i].label;
  o << "\n\n";
  if (!sc.description.empty()) o << sc.description << "\n\n";
  o << "Plant `" << name_of(sc.sim.plant) << "` (" << name_of(sc.vehicle.model) << "), dt = " << sc.sim.dt << " s, scenario `" << sc.file << "`.";
  o << " Differences are against `" << base.label << "`.\n\n| metric |";
  for (const auto& r : runs) o << " " << r.label << " |";
  for (std::size_t i = 0; i + 1 < runs.size(); ++i) o << " " << runs[i].label << " - " << base.label << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < 2 * runs.size() - 1; ++i) o << "---:|";
  o << "\n";
  for (const auto& name : metric_names()) {
    bool any = false;
    for (const auto& r : runs) any = any || r.result->metrics.at(name).has_value();
    if (!any) continue;
    o << "| " << name << " |";
    for (const auto& r : runs) o << " " << fmt(r.result->metrics.at(name), 5) << " |";
    const auto b = base.result->metrics.at(name);
    for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
      const auto a = runs[i].result->metrics.at(name);
      std::optional<double> d;
      if (a && b) d = *a - *b;
      o << " " << fmt(d, 4) << " |";
    }
    o << "\n";
  }
  const auto& first = runs.front();
  if (!first.result->checks.empty()) {
    o << "\nExpectations of the scenario (" << first.label << "):\n\n";
    for (const auto& c : first.result->checks)
      o << "- `" << c.bound.metric << "` in [" << fmt(c.bound.min) << ", " << fmt(c.bound.max) << "]: " << fmt(c.value, 6)
        << (c.pass ? " — pass" : " — **FAILED**") << "\n";
  }
  if (!plots.empty()) {
    o << "\n## Figures\n\n";
    for (const auto& p : plots) o << "![" << p << "](" << p << ")\n\n";
  } else {
    o << "\nNo figures (gnuplot not found, or --no-plots).\n";
  }
  return o.str();
}

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::vector<std::string> write_comparison_plots(const std::string& dir, const std::vector<ComparedRun>& runs) {
  const fs::path d(dir);
  const Scenario& sc = *runs.front().sc;
  fs::create_directories(d / "plots");
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  auto csv = [&](std::size_t i) { return "'" + (d / runs[i].subdir / "timeseries.csv").string() + "'"; };
  auto lc = [&](std::size_t i) { return std::string(" lc rgb '") + colours[i % 6] + "'"; };
  struct Fig {
    std::string file, title, ylabel, plot;
  };
  std::vector<Fig> figs;
  const bool car = sc.car();
  const int n_wheels = car ? 4 : 1;
  const char* wheel_names[] = {"front-left", "front-right", "rear-left", "rear-right"};
  for (int w = 0; w < n_wheels; ++w) {
    const std::string W = "w" + std::to_string(w) + "_";
    const std::string suffix = car ? "_" + W.substr(0, W.size() - 1) : "";
    const std::string which = car ? std::string(", wheel ") + std::to_string(w) + " (" + wheel_names[w] + ")" : "";
    std::string p;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i) p += ", ";
      p += csv(i) + " u 't':'v' w l lw 2" + lc(i) + " t 'v, " + runs[i].label + "', " + csv(i) + " u 't':'" + W +
           "speed' w l lw 2 dt 2" + lc(i) + " t 'r w, " + runs[i].label + "'";
    }
    figs.push_back({"speeds" + suffix + ".png", "Vehicle speed v and wheel speed r w (paper Fig. 2, 3)" + which, "speed [m/s]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i) p += ", ";
      p += csv(i) + " u 't':'" + W + "slip' w l lw 2" + lc(i) + " t 'slip, " + runs[i].label + "'";
    }
    p += ", " + csv(0) + " u 't':(column('" + W + "active') > 0 ? column('" + W + "slip_ref') : NaN) w l lw 2 dt 2 lc rgb '#000000' t 'slip_ref, " + runs[0].label + "'";
    figs.push_back({"slip" + suffix + ".png", "Slip against slip_ref (paper Fig. 4)" + which, "slip [1]", p});
    p = csv(0) + " u 't':'" + W + "brake_demand' w l lw 2 dt 2 lc rgb '#555555' t 'driver demand'";
    for (std::size_t i = 0; i < runs.size(); ++i) p += ", " + csv(i) + " u 't':'" + W + "brake_torque' w l lw 2" + lc(i) + " t 'applied, " + runs[i].label + "'";
    figs.push_back({"brake_torque" + suffix + ".png", "Brake torque (paper Fig. 1)" + which, "torque [N m]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i) p += ", ";
      p += csv(i) + " u 't':'" + W + "control' w l lw 2" + lc(i) + " t 'u, " + runs[i].label + "', " + csv(i) + " u 't':'" + W +
           "torque' w l lw 1 dt 3" + lc(i) + " t 'T on the wheel, " + runs[i].label + "'";
    }
    figs.push_back({"control" + suffix + ".png", "Control signal u and wheel torque T (paper Fig. 6)" + which, "torque [N m]", p});
    p = csv(0) + " u 't':'" + W + "mu' w l lw 2 lc rgb '#000000' t 'mu (road)'";
    for (std::size_t i = 0; i < runs.size(); ++i)
      p += ", " + csv(i) + " u 't':(column('" + W + "active') > 0 ? column('" + W + "mu_est') : NaN) w l lw 2" + lc(i) + " t 'mu_hat, " + runs[i].label + "'";
    figs.push_back({"mu" + suffix + ".png", "Road friction mu and estimate mu_hat (paper Fig. 5)" + which, "friction [1]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) p += (i ? ", " : "") + csv(i) + " u 't':'" + W + "fx' w l lw 2" + lc(i) + " t '" + runs[i].label + "'";
    figs.push_back({"force" + suffix + ".png", "Tire force F_x" + which, "F_x [N]", p});
  }
  if (car) {
    std::string p;
    for (std::size_t i = 0; i < runs.size(); ++i) p += (i ? ", " : "") + csv(i) + " u 't':'yaw_rate' w l lw 2" + lc(i) + " t '" + runs[i].label + "'";
    figs.push_back({"yaw_rate.png", "Yaw rate", "yaw rate [rad/s]", p});
    p.clear();
    for (std::size_t i = 0; i < runs.size(); ++i) p += (i ? ", " : "") + csv(i) + " u 'x':'y' w l lw 2" + lc(i) + " t '" + runs[i].label + "'";
    figs.push_back({"path.png", "Path of the centre of gravity", "y [m] (left)", p});
  }
  std::ostringstream gp;
  gp << "set datafile separator ','\nset key autotitle columnhead\nset terminal pngcairo noenhanced size 1000,560 font 'DejaVu Sans,11'\n"
        "set grid\nset key outside bottom center horizontal\n";
  std::vector<std::string> files;
  for (const auto& f : figs) {
    gp << "set output '" << (d / "plots" / f.file).string() << "'\n";
    gp << "set title " << json_string(sc.name + ": " + f.title) << "\n";
    gp << "set xlabel '" << (f.file == "path.png" ? "x [m]" : "time [s]") << "'\n";
    gp << "set ylabel '" << f.ylabel << "'\n";
    gp << "plot " << f.plot << "\n";
    files.push_back("plots/" + f.file);
  }
  gp << "unset output\n";
  const std::string script = (d / "plots" / "figures.gp").string();
  write_file_atomic(script, gp.str());
  const std::string cmd = "gnuplot '" + script + "' 2>'" + (d / "plots" / "gnuplot.log").string() + "'";
  if (std::system(cmd.c_str()) != 0)
    throw std::runtime_error("gnuplot failed; see " + (d / "plots" / "gnuplot.log").string());
  std::error_code ec;
  if (fs::file_size(d / "plots" / "gnuplot.log", ec) == 0) fs::remove(d / "plots" / "gnuplot.log", ec);
  return files;
}

}  // namespace tl
