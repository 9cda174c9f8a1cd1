// tractionlab: run a scenario, or compare it against no controller.
//   tractionlab run FILE [--out DIR] [--set key.path=value ...] [--no-csv] [--quiet]
//   tractionlab compare FILE [--out DIR] [--set ...] [--no-plots] [--quiet]
//   tractionlab check FILE [--set ...]
// Exit: 0 every expectation holds, 1 one fails, 2 bad input, 3 non-finite state.
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <sstream>
#include <vector>

#include "frames.hpp"

#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/io/format.hpp"
#include "tractionlab/report/comparison.hpp"
#include "tractionlab/report/gnuplot.hpp"
#include "tractionlab/run/dir_run.hpp"
#include "tractionlab/run/summary.hpp"
#include "tractionlab/study/execute_run.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace tl::cli {
int sweep_main(int argc, char** argv);  // cli/sweep_cli.cpp
int merge_main(int argc, char** argv);
}  // namespace tl::cli

namespace {

constexpr int kExitBadInput = 2;

const char* kUsage =
    "usage:\n"
    "  tractionlab run FILE [--out DIR] [--set key.path=value ...] [--no-csv] [--quiet] [--frames DIR] [--video FILE.mp4]\n"
    "  tractionlab compare FILE [--out DIR] [--set ...] [--controllers a,b,...] [--no-plots] [--quiet]\n"
    "                      [--frames DIR] [--video FILE.mp4]\n"
    "  tractionlab check FILE [--set key.path=value ...]\n"
    "  tractionlab sweep FILE [--out DIR] [--grid key=a:b:step|key=v1,v2,...]... [--samples N --seed S\n"
    "                    --vary key=uniform(a,b)|normal(m,s)|choice(v1,...)]... [--set ...] [--compare]\n"
    "                    [-j N] [--shard I/N] [--csv] [--metric NAME]... [--no-plots] [--quiet] [--dry-run]\n"
    "  tractionlab merge DIR... [--out DIR] [--metric NAME]... [--no-plots]\n"
    "run:     DIR/timeseries.csv, DIR/summary.json (default DIR: results/<scenario name>)\n"
    "compare: DIR/on/, DIR/off/ (controller.type: none), DIR/comparison.json, DIR/comparison.md, DIR/plots/*.png;\n"
    "         with --controllers (adaptive_smc, bang_bang, rule_based, none): DIR/<controller>/ each\n"
    "frames:  PNG frames (--frames DIR) or an mp4 (--video, needs ffmpeg); compare renders the runs side by side;\n"
    "         a render: section in the scenario sets size, fps, camera, HUD and writes DIR/frames by default\n"
    "check:   validate the scenario only\n"
    "sweep:   DIR/manifest.json, DIR/runs/<id>/, DIR/sweep.csv, DIR/plots/ (README, Sweeps)\n"
    "merge:   shards' DIR... into one sweep.csv and plots\n"
    "exit status: 0 all expectations hold, 1 an expectation fails, 2 bad input, 3 non-finite state\n";

struct Args {
  std::string command, file, out;
  std::vector<tl::Override> overrides;
  bool csv = true, quiet = false, plots = true;
  std::string frames, video;             // --frames DIR, --video FILE.mp4
  std::vector<std::string> controllers;  // compare --controllers a,b,c
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) throw UsageError("missing command");
  a.command = argv[1];
  if (a.command != "run" && a.command != "compare" && a.command != "check")
    throw UsageError("unknown command '" + a.command + "' (expected run, compare or check)");
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](const char* opt) -> std::string {
      if (i + 1 >= argc) throw UsageError(std::string(opt) + " needs a value");
      return argv[++i];
    };
    if (s == "--out") a.out = value("--out");
    else if (s == "--set") a.overrides.push_back(tl::parse_override(value("--set")));
    else if (s.rfind("--set=", 0) == 0) a.overrides.push_back(tl::parse_override(s.substr(6)));
    else if (s == "--no-csv") a.csv = false;
    else if (s == "--no-plots") a.plots = false;
    else if (s == "--quiet") a.quiet = true;
    else if (s == "--frames") a.frames = value("--frames");
    else if (s == "--video") a.video = value("--video");
    else if (s == "--controllers" && a.command == "compare") {
      std::stringstream ss(value("--controllers"));
      for (std::string c; std::getline(ss, c, ',');) {
        if (c != "none" && c != "adaptive_smc" && c != "bang_bang" && c != "rule_based")
          throw UsageError("--controllers: unknown controller '" + c + "' (expected adaptive_smc, bang_bang, rule_based, none)");
        a.controllers.push_back(c);
      }
      if (a.controllers.empty()) throw UsageError("--controllers needs a comma-separated list");
    }
    else if (!s.empty() && s[0] == '-') throw UsageError("unknown option '" + s + "'");
    else if (a.file.empty()) a.file = s;
    else throw UsageError("more than one scenario file ('" + a.file + "', '" + s + "')");
  }
  if (a.file.empty()) throw UsageError("missing scenario FILE");
  return a;
}

int exit_code(const tl::RunResult& r) { return static_cast<int>(r.status); }

// The frames a command asks for: --frames/--video, or the scenario's render:
// section (frames into DIR/frames).
tl::cli::FrameRequest frame_request(const Args& a, const tl::Scenario& sc, const fs::path& dir) {
  tl::cli::FrameRequest fr;
  fr.frames_dir = a.frames;
  fr.video = a.video;
  if (!fr.any() && sc.render.enabled) fr.frames_dir = (dir / "frames").string();
  fr.progress = !a.quiet;
  return fr;
}

// Runs stepped in lockstep (for side-by-side frames), each into its folder; each
// result completed by its studies (study/execute_run.hpp), then written.
std::vector<tl::RunResult> run_lockstep(const std::vector<tl::Scenario>& scs, const std::vector<fs::path>& dirs,
                                        const std::vector<std::string>& labels, bool csv,
                                        const tl::cli::FrameRequest& fr) {
#ifndef TL_HAVE_RENDER
  // Refuse before any output folder exists.
  if (fr.any()) throw std::runtime_error("this build has no renderer (configure with -DTL_ENABLE_RENDER=ON)");
#endif
  std::vector<std::unique_ptr<tl::DirRun>> runs;
  for (std::size_t i = 0; i < scs.size(); ++i) runs.push_back(std::make_unique<tl::DirRun>(scs[i], dirs[i].string(), csv));
  std::vector<const tl::Simulation*> sims;
  for (auto& r : runs) sims.push_back(&r->sim());
#ifdef TL_HAVE_RENDER
  std::unique_ptr<tl::cli::FrameRecorderApi> rec;
  if (fr.any()) rec = tl::cli::make_frame_recorder(fr, scs.front(), labels);
  if (rec) rec->observe(sims);
#else
  (void)labels;
#endif
  for (bool any = true; any;) {
    any = false;
    for (auto& r : runs)
      if (!r->sim().done()) {
        r->sim().step();
        any = true;
      }
#ifdef TL_HAVE_RENDER
    if (rec) rec->observe(sims);
#endif
  }
#ifdef TL_HAVE_RENDER
  if (rec) {
    rec->finish(sims);
    if (fr.progress && !fr.frames_dir.empty()) std::cout << "  frames: " << rec->frames() << " in " << fr.frames_dir << "\n";
    if (fr.progress && !fr.video.empty()) std::cout << "  video: " << fr.video << "\n";
  }
#endif
  std::vector<tl::RunResult> out;
  for (auto& r : runs) {
    out.push_back(tl::complete_result(r->sim()));
    r->finish(out.back());
  }
  return out;
}

void report_failures(const tl::Scenario& sc, const tl::RunResult& r) {
  for (const auto& c : r.checks)
    if (!c.pass)
      std::cerr << c.bound.where << ": expectation failed: " << c.bound.metric << " = " << tl::io::json_number(c.value)
                << ", bound [" << tl::io::json_number(c.bound.min) << ", " << tl::io::json_number(c.bound.max) << "]\n";
  if (r.status == tl::RunStatus::NonFinite) std::cerr << sc.file << ": " << r.message << "\n";
}

int cmd_run(const Args& a, const tl::Scenario& sc) {
  const fs::path dir = a.out.empty() ? fs::path("results") / sc.name : fs::path(a.out);
  const tl::RunResult r = run_lockstep({sc}, {dir}, {sc.controller.type}, a.csv, frame_request(a, sc, dir)).front();
  if (!a.quiet || r.status != tl::RunStatus::Ok) std::cout << tl::summary_table(sc, r);
  if (!a.quiet) std::cout << "  output: " << dir.string() << "\n";
  report_failures(sc, r);
  return exit_code(r);
}

int cmd_compare(const Args& a, const tl::Scenario& base) {
  const fs::path dir = a.out.empty() ? fs::path("results") / (base.name + "-compare") : fs::path(a.out);
  // Default: the scenario as written ("on") against controller.type none ("off").
  std::vector<tl::Scenario> scs;
  std::vector<std::string> labels, subdirs;
  auto with_type = [&](const std::string& type) {
    tl::Scenario s = base;
    s.controller.type = type;
    s.controller_rear.type = type;
    return s;
  };
  if (a.controllers.empty()) {
    scs = {base, with_type("none")};
    // ABS for a braking law, TCS for a traction-only one (slip_ref < 0).
    const bool tcs = base.controller.type == "adaptive_smc" && !base.controller.smc.slip_ref_braking;
    const std::string what = tcs ? "TCS" : "ABS";
    labels = {base.controller.type == "none" ? "as written" : what + " on (" + base.controller.type + ")", what + " off"};
    subdirs = {"on", "off"};
  } else {
    for (const auto& c : a.controllers) {
      scs.push_back(with_type(c));
      labels.push_back(c);
      subdirs.push_back(c);
    }
  }
  for (std::size_t i = 1; i < scs.size(); ++i) scs[i].expect.clear();  // the bounds describe the first run
  std::vector<fs::path> dirs;
  for (const auto& s : subdirs) dirs.push_back(dir / s);
  const std::vector<tl::RunResult> results = run_lockstep(scs, dirs, labels, true, frame_request(a, base, dir));
  std::vector<tl::report::ComparedRun> runs;
  for (std::size_t i = 0; i < scs.size(); ++i) runs.push_back({labels[i], subdirs[i], &scs[i], &results[i]});
  std::vector<std::string> plots;
  if (a.plots) {
    if (tl::report::gnuplot_available()) {
      plots = tl::report::write_comparison_plots(dir.string(), runs);
    } else {
      std::cerr << "warning: gnuplot not found, no figures written (apt-get install gnuplot-nox)\n";
    }
  }
  tl::io::write_file_atomic((dir / "comparison.json").string(), tl::report::comparison_json(runs));
  tl::io::write_file_atomic((dir / "comparison.md").string(), tl::report::comparison_markdown(runs, plots));
  if (!a.quiet) {
    for (std::size_t i = 0; i < scs.size(); ++i) std::cout << tl::summary_table(scs[i], results[i]);
    std::cout << "  report: " << (dir / "comparison.md").string() << "\n";
  }
  report_failures(scs.front(), results.front());
  for (const auto& r : results)
    if (r.status == tl::RunStatus::NonFinite) return 3;
  return exit_code(results.front());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::cout << kUsage;
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "sweep") == 0) return tl::cli::sweep_main(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "merge") == 0) return tl::cli::merge_main(argc, argv);
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "tractionlab: " << e.what() << "\n" << kUsage;
    return kExitBadInput;
  } catch (const tl::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  tl::Scenario sc;
  try {
    sc = tl::load_scenario(a.file, a.overrides);
  } catch (const tl::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  if (a.command == "check") {
    std::cout << a.file << ": ok (" << sc.name << ")\n";
    return 0;
  }
  try {
    return a.command == "run" ? cmd_run(a, sc) : cmd_compare(a, sc);
  } catch (const std::exception& e) {
    std::cerr << "tractionlab: " << e.what() << "\n";
    return kExitBadInput;
  }
}
