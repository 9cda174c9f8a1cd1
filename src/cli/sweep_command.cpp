// tractionlab sweep: the command-line side of src/study/sweep*.cpp.
//   tractionlab sweep FILE [--out DIR] [--grid key=a:b:step | --grid key=v1,v2,...]...
//                     [--samples N --seed S --vary key=uniform(a,b)|normal(m,s)|choice(v1,...)]...
//                     [--set key=value]... [--compare] [-j N] [--shard I/N] [--csv] [--metric NAME]...
//                     [--no-plots] [--quiet] [--dry-run]
// Exit: 0 every run of this invocation has a summary (whatever its status), 1 a run
// failed without one, 2 bad input, 4 an output cannot be written, 5 internal error.
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "options.hpp"
#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/run/output_estimate.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/metrics.hpp"
#include "tractionlab/study/sweep.hpp"

namespace fs = std::filesystem;
namespace sw = tl::sweep;

namespace tl::cli {
namespace {

// A sweep that runs lists every run in manifest.json and sweep.csv (in memory): at most this many.
constexpr std::size_t kMaxListedRuns = 10000000;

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

}  // namespace

int sweep_main(int argc, char** argv) {
  const std::string prefix = "tractionlab sweep: ";
  sw::SweepSpec spec;
  std::string out;
  int jobs = default_jobs();
  std::optional<sw::Shard> shard;
  bool csv = false, plots = true, quiet = false, dry = false;
  std::vector<std::string> metrics;
  std::string text;
  std::optional<sw::Expansion> expansion;
  double per_run_bytes = 0.0;  // run/output_estimate.hpp, of the scenario with --set
  try {
    auto jobs_value = [&](const std::string& opt, const std::string& v) { jobs = static_cast<int>(parse_long(opt, v)); };
    OptionParser p(" for sweep");
    p.value("--out", [&](const std::string&, const std::string& v) { out = v; })
        .value("--grid", [&](const std::string&, const std::string& v) { spec.grid.push_back(sw::parse_grid(v)); })
        .value("--vary", [&](const std::string&, const std::string& v) { spec.vary.push_back(sw::parse_vary(v)); })
        .value("--samples", [&](const std::string& opt, const std::string& v) {
          spec.samples = parse_long(opt, v);
          spec.samples = spec.samples < 0 ? 0 : spec.samples;
        })
        .value("--seed", [&](const std::string& opt, const std::string& v) { spec.seed = static_cast<std::uint64_t>(parse_long(opt, v)); })
        .value("--set", [&](const std::string&, const std::string& v) { spec.sets.push_back(parse_override(v)); })
        .flag("--compare", [&] { spec.compare = true; })
        .value("-j", jobs_value, OptionParser::Attached)
        .value("--jobs", jobs_value)
        .value("--shard", [&](const std::string&, const std::string& v) { shard = sw::parse_shard(v); })
        .flag("--csv", [&] { csv = true; })
        .value("--metric", [&](const std::string&, const std::string& v) { metrics.push_back(v); })
        .flag("--no-plots", [&] { plots = false; })
        .flag("--quiet", [&] { quiet = true; })
        .flag("--dry-run", [&] { dry = true; })
        .positional([&](const std::string& s) {
          if (!spec.file.empty()) throw sw::SweepError("more than one scenario file ('" + spec.file + "', '" + s + "')");
          spec.file = s;
        });
    p.parse(argc, argv, 2);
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

    try {
      text = io::read_file(spec.file);
    } catch (const io::IoError&) {
      throw ScenarioError(spec.file + ":1:1: cannot open the file (expected a readable scenario file)");
    }
    const Scenario base = load_scenario_text(text, spec.file, spec.sets);  // the file and --set alone
    expansion.emplace(spec);  // the runs as a stream: nothing is held per run
    if (!dry && expansion->size() > kMaxListedRuns)
      throw sw::SweepError("the sweep has " + std::to_string(expansion->size()) +
                           " runs; manifest.json and sweep.csv list every run, so a sweep that runs has at most 1e7 "
                           "(--dry-run lists any number; split the sweep with --set or a smaller --samples)");
    // Every expanded scenario, before anything runs (a dry run: those it lists, so
    // that any number of runs streams).
    const std::size_t first = dry ? static_cast<std::size_t>(shard->index) : 0;
    const std::size_t stride = dry ? static_cast<std::size_t>(shard->count) : 1;
    for (std::size_t i = first; i < expansion->size(); i += stride) sw::validate_run(spec, text, expansion->at(i));
    if (out.empty()) out = (fs::path("results") / (base.name + "-sweep")).string();
    per_run_bytes = run_output_bytes(base, csv);
  } catch (...) {
    return report_exception(prefix);
  }

  const std::size_t n_runs = expansion->size();
  const auto k = static_cast<std::size_t>(shard->index), n = static_cast<std::size_t>(shard->count);
  if (dry) {  // streamed: any number of runs in constant memory
    std::cout << n_runs << " runs; shard " << shard->index << "/" << shard->count << " has "
              << (n_runs > k ? (n_runs - k + n - 1) / n : 0) << "\n";
    for (std::size_t p = k; p < n_runs && std::cout; p += n) {
      const sw::RunSpec r = expansion->at(p);
      std::cout << r.id << "  seed " << r.seed;
      for (const auto& [key, v] : r.values) std::cout << "  " << key << "=" << v;
      std::cout << "\n";
    }
    return kExitOk;
  }
  std::vector<sw::RunSpec> runs;  // at most kMaxListedRuns: the manifest lists them
  std::vector<std::size_t> positions;
  try {
    runs = sw::expand(spec);
    positions = sw::shard_positions(runs.size(), *shard);
  } catch (...) {
    return report_exception(prefix);
  }
  // What this shard's runs will write, before anything is (exit 2 if it cannot fit).
  if (const auto avail = free_bytes(out); avail && per_run_bytes * static_cast<double>(positions.size()) > *avail) {
    std::cerr << prefix << "the " << positions.size() << " runs of this shard may write up to about "
              << human_bytes(per_run_bytes * static_cast<double>(positions.size())) << " into " << out << ", which has "
              << human_bytes(*avail) << " free; " << (csv ? "leave out --csv, " : "") << "shorten sim.duration or split the sweep\n";
    return kExitBadInput;
  }

  const fs::path od(out);
  const std::string manifest = sw::manifest_json(spec, text, runs);
  try {
    fs::create_directories(od);
    std::error_code ec;
    if (fs::is_regular_file(od / "manifest.json", ec)) {
      if (io::read_file((od / "manifest.json").string()) != manifest) {
        std::cerr << prefix << (od / "manifest.json").string()
                  << " describes a different sweep (another scenario, axes or --set); use another --out\n";
        return kExitBadInput;
      }
    } else {
      io::write_file_atomic((od / "manifest.json").string(), manifest, io::Writers::Shared);
    }
  } catch (...) {
    return report_exception(prefix);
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
  } catch (...) {
    return report_exception(prefix);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet)
    std::cout << "sweep: " << rep.ran << " run, " << rep.skipped << " already complete (resumed), " << rep.failed
              << " failed without a summary, " << fmt_duration(wall) << "\n";
  if (rep.busy)
    std::cerr << prefix << rep.busy << " runs were being written by another process (their folders are locked); "
              << "rerun when it is done to collect them\n";

  // When every run of the manifest has a result here, write the table and figures.
  try {
    const sw::Manifest m = sw::read_manifest(out);
    const auto rows = sw::collect(m, {out});
    std::size_t missing = 0;
    for (const auto& r : rows) missing += r.status == "missing";
    if (missing == 0) {
      write_sweep_outputs(m, rows, od, plots, metrics, quiet);
    } else if (!quiet) {
      std::cout << "  " << missing << " of " << rows.size()
                << " runs of the sweep are in other shards; when all are done: tractionlab merge DIR...\n";
    }
  } catch (...) {
    return report_exception(prefix);
  }
  return rep.failed ? kExitExpectationFailed : kExitOk;
}

}  // namespace tl::cli
