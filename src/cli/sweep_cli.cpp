// tractionlab sweep / merge: the command-line side of src/study/sweep.cpp.
//   tractionlab sweep FILE [--out DIR] [--grid key=a:b:step | --grid key=v1,v2,...]...
//                     [--samples N --seed S --vary key=uniform(a,b)|normal(m,s)|choice(v1,...)]...
//                     [--set key=value]... [--compare] [-j N] [--shard I/N] [--csv] [--metric NAME]...
//                     [--no-plots] [--quiet] [--dry-run]
//   tractionlab merge DIR... [--out DIR] [--metric NAME]... [--no-plots]
// Exit: 0 every run of this invocation has a summary (whatever its status), 1 a run
// failed without one (merge: a run of the manifest has no result), 2 bad input.
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/report/gnuplot.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/metrics.hpp"
#include "tractionlab/study/sweep.hpp"

namespace fs = std::filesystem;
namespace sw = tl::sweep;

namespace tl::cli {
namespace {

constexpr int kExitBadInput = 2;

int default_jobs() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));  // respects Slurm's cgroup/affinity
  return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

long parse_long(const std::string& opt, const std::string& s) {
  std::size_t pos = 0;
  long v = 0;
  try {
    v = std::stol(s, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != s.size()) throw sw::SweepError(opt + " " + s + ": expected a whole number");
  return v;
}

std::string fmt_duration(double s) {
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else if (s >= 60) std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(b, sizeof b, "%.1fs", s);
  return b;
}

bool write_outputs(const sw::Manifest& m, const std::vector<sw::MergedRow>& rows, const fs::path& out, bool plots,
                   const std::vector<std::string>& metrics, bool quiet) {
  io::write_file_atomic((out / "sweep.csv").string(), sw::sweep_csv(m, rows), io::Writers::Shared);
  if (!quiet) std::cout << "  table: " << (out / "sweep.csv").string() << " (" << rows.size() << " runs)\n";
  if (!plots) return true;
  if (!report::gnuplot_available()) {
    std::cerr << "warning: gnuplot not found, no figures written (apt-get install gnuplot-nox)\n";
    return true;
  }
  const auto files = sw::write_sweep_plots(m, rows, (out / "plots").string(), metrics);
  if (!quiet)
    for (const auto& f : files) std::cout << "  figure: " << (out / "plots" / f).string() << "\n";
  return true;
}

}  // namespace

int sweep_main(int argc, char** argv) {
  sw::SweepSpec spec;
  std::string out;
  int jobs = default_jobs();
  std::optional<sw::Shard> shard;
  bool csv = false, plots = true, quiet = false, dry = false;
  std::vector<std::string> metrics;
  std::string text;
  std::vector<sw::RunSpec> runs;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string s = argv[i];
      auto value = [&](const std::string& opt) -> std::string {
        if (i + 1 >= argc) throw sw::SweepError(opt + " needs a value");
        return argv[++i];
      };
      if (s == "--out") out = value(s);
      else if (s == "--grid") spec.grid.push_back(sw::parse_grid(value(s)));
      else if (s == "--vary") spec.vary.push_back(sw::parse_vary(value(s)));
      else if (s == "--samples") spec.samples = parse_long(s, value(s)), spec.samples = spec.samples < 0 ? 0 : spec.samples;
      else if (s == "--seed") spec.seed = static_cast<std::uint64_t>(parse_long(s, value(s)));
      else if (s == "--set") spec.sets.push_back(parse_override(value(s)));
      else if (s == "--compare") spec.compare = true;
      else if (s == "-j" || s == "--jobs") jobs = static_cast<int>(parse_long(s, value(s)));
      else if (s.rfind("-j", 0) == 0 && s.size() > 2 && s[2] != '-') jobs = static_cast<int>(parse_long("-j", s.substr(2)));
      else if (s == "--shard") shard = sw::parse_shard(value(s));
      else if (s == "--csv") csv = true;
      else if (s == "--metric") metrics.push_back(value(s));
      else if (s == "--no-plots") plots = false;
      else if (s == "--quiet") quiet = true;
      else if (s == "--dry-run") dry = true;
      else if (!s.empty() && s[0] == '-') throw sw::SweepError("unknown option '" + s + "' for sweep");
      else if (spec.file.empty()) spec.file = s;
      else throw sw::SweepError("more than one scenario file ('" + spec.file + "', '" + s + "')");
    }
    if (spec.file.empty()) throw sw::SweepError("missing scenario FILE");
    if (jobs < 1) throw sw::SweepError("-j " + std::to_string(jobs) + ": expected at least 1 process");
    if (metrics.empty()) metrics = {"stopping_distance_m"};
    for (const auto& mname : metrics) {
      bool known = false;
      for (const auto& k : metric_names()) known = known || k == mname;
      if (!known) throw sw::SweepError("--metric " + mname + ": unknown metric (expected a key of summary.json, docs/metrics.md)");
    }
    if (!shard) shard = sw::shard_from_environment();
    if (!shard) shard = sw::Shard{};

    std::ifstream in(spec.file, std::ios::binary);
    if (!in) throw ScenarioError(spec.file + ":1:1: cannot open the file (expected a readable scenario file)");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
    const Scenario base = load_scenario_text(text, spec.file, spec.sets);  // the file and --set alone
    runs = sw::expand(spec);
    sw::validate(spec, text, runs);  // every expanded scenario, before anything runs
    if (out.empty()) out = (fs::path("results") / (base.name + "-sweep")).string();
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const sw::SweepError& e) {
    std::cerr << "tractionlab sweep: " << e.what() << "\n";
    return kExitBadInput;
  }

  const auto positions = sw::shard_positions(runs.size(), *shard);
  if (dry) {
    std::cout << runs.size() << " runs; shard " << shard->index << "/" << shard->count << " has " << positions.size() << "\n";
    for (std::size_t p : positions) {
      std::cout << runs[p].id << "  seed " << runs[p].seed;
      for (const auto& [k, v] : runs[p].values) std::cout << "  " << k << "=" << v;
      std::cout << "\n";
    }
    return 0;
  }

  const fs::path od(out);
  const std::string manifest = sw::manifest_json(spec, text, runs);
  try {
    fs::create_directories(od);
    std::error_code ec;
    if (fs::is_regular_file(od / "manifest.json", ec)) {
      std::ifstream f(od / "manifest.json", std::ios::binary);
      std::stringstream old;
      old << f.rdbuf();
      if (old.str() != manifest) {
        std::cerr << "tractionlab sweep: " << (od / "manifest.json").string()
                  << " describes a different sweep (another scenario, axes or --set); use another --out\n";
        return kExitBadInput;
      }
    } else {
      io::write_file_atomic((od / "manifest.json").string(), manifest, io::Writers::Shared);
    }
  } catch (const std::exception& e) {
    std::cerr << "tractionlab sweep: " << e.what() << "\n";
    return kExitBadInput;
  }

  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = isatty(2);
  double last_print = -1e9;
  sw::ExecOptions opt;
  opt.jobs = jobs;
  opt.csv = csv;
  if (!quiet)
    opt.progress = [&](std::size_t done, std::size_t total, std::size_t failed, const std::string&) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!tty && done != total && el - last_print < 5.0) return;
      last_print = el;
      const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
      const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
      const int width = 24;
      const int filled = total ? static_cast<int>(width * done / total) : width;
      std::fprintf(stderr, "%s[%s%s] %zu/%zu runs  %zu failed  %.1f runs/s  %s left%s", tty ? "\r" : "",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total, failed, rate,
                   fmt_duration(left).c_str(), tty ? "   " : "\n");
      if (tty && done == total) std::fputc('\n', stderr);
    };
  sw::ExecReport rep;
  try {
    if (!quiet)
      std::cerr << "sweep: " << runs.size() << " runs, shard " << shard->index << "/" << shard->count << ": "
                << positions.size() << " runs, " << jobs << " processes, into " << od.string() << "\n";
    rep = sw::execute(spec, text, runs, positions, out, opt);
  } catch (const std::exception& e) {
    std::cerr << "tractionlab sweep: " << e.what() << "\n";
    return kExitBadInput;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet)
    std::cout << "sweep: " << rep.ran << " run, " << rep.skipped << " already complete (resumed), " << rep.failed
              << " failed without a summary, " << fmt_duration(wall) << "\n";

  // When every run of the manifest has a result here, write the table and figures.
  try {
    const sw::Manifest m = sw::read_manifest(out);
    const auto rows = sw::collect(m, {out});
    std::size_t missing = 0;
    for (const auto& r : rows) missing += r.status == "missing";
    if (missing == 0) {
      write_outputs(m, rows, od, plots, metrics, quiet);
    } else if (!quiet) {
      std::cout << "  " << missing << " of " << rows.size()
                << " runs of the sweep are in other shards; when all are done: tractionlab merge DIR...\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "tractionlab sweep: " << e.what() << "\n";
    return 1;
  }
  return rep.failed ? 1 : 0;
}

int merge_main(int argc, char** argv) {
  std::vector<std::string> dirs, metrics;
  std::string out;
  bool plots = true, quiet = false;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string s = argv[i];
      auto value = [&](const std::string& opt) -> std::string {
        if (i + 1 >= argc) throw sw::SweepError(opt + " needs a value");
        return argv[++i];
      };
      if (s == "--out") out = value(s);
      else if (s == "--metric") metrics.push_back(value(s));
      else if (s == "--no-plots") plots = false;
      else if (s == "--quiet") quiet = true;
      else if (!s.empty() && s[0] == '-') throw sw::SweepError("unknown option '" + s + "' for merge");
      else dirs.push_back(s);
    }
    if (dirs.empty()) throw sw::SweepError("missing DIR (expected one or more sweep folders)");
    if (metrics.empty()) metrics = {"stopping_distance_m"};
    const sw::Manifest m = sw::read_manifest(dirs[0]);
    for (std::size_t i = 1; i < dirs.size(); ++i)
      if (sw::read_manifest(dirs[i]).text != m.text)
        throw sw::SweepError(dirs[i] + " holds a different sweep than " + dirs[0] + " (manifest.json differs)");
    if (out.empty()) out = dirs[0];
    const fs::path od(out);
    fs::create_directories(od);
    std::error_code ec;
    if (!fs::is_regular_file(od / "manifest.json", ec)) io::write_file_atomic((od / "manifest.json").string(), m.text, io::Writers::Shared);
    else if (sw::read_manifest(out).text != m.text)
      throw sw::SweepError(out + " holds a different sweep (manifest.json differs)");
    const auto rows = sw::collect(m, dirs);
    std::size_t missing = 0, failed = 0;
    for (const auto& r : rows) {
      missing += r.status == "missing";
      failed += r.status != "ok" && r.status != "missing";
    }
    write_outputs(m, rows, od, plots, metrics, quiet);
    if (!quiet) std::cout << "merge: " << rows.size() << " runs, " << failed << " not ok, " << missing << " missing\n";
    if (missing) {
      std::cerr << "tractionlab merge: " << missing << " runs have no result yet (status missing in sweep.csv)\n";
      return 1;
    }
    return 0;
  } catch (const sw::SweepError& e) {
    std::cerr << "tractionlab merge: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tractionlab merge: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace tl::cli
