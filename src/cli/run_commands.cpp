// tractionlab run / compare / check: one scenario, one run or several side by side.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "frames.hpp"
#include "options.hpp"
#include "tractionlab/scenario/registry.hpp"
#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/io/format.hpp"
#include "tractionlab/io/process.hpp"
#include "tractionlab/report/comparison.hpp"
#include "tractionlab/report/gnuplot.hpp"
#include "tractionlab/run/dir_run.hpp"
#include "tractionlab/run/output_estimate.hpp"
#include "tractionlab/run/output_folder.hpp"
#include "tractionlab/run/summary.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/study/execute_run.hpp"

namespace fs = std::filesystem;

namespace tl::cli {
namespace {

struct Args {
  std::string command, file, out;
  std::vector<Override> overrides;
  bool csv = true, quiet = false, plots = true;
  std::string frames, video;             // --frames DIR, --video FILE.mp4
  std::vector<std::string> controllers;  // compare --controllers a,b,c
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) throw UsageError("missing command");
  a.command = argv[1];
  if (a.command != "run" && a.command != "compare" && a.command != "check")
    throw UsageError("unknown command '" + a.command + "' (expected run, compare or check)");
  auto into = [](std::string& field) { return [&field](const std::string&, const std::string& v) { field = v; }; };
  OptionParser p;
  p.value("--out", into(a.out))
      .value("--set", [&](const std::string&, const std::string& v) { a.overrides.push_back(parse_override(v)); },
             OptionParser::Inline)
      .flag("--no-csv", [&] { a.csv = false; })
      .flag("--no-plots", [&] { a.plots = false; })
      .flag("--quiet", [&] { a.quiet = true; })
      .value("--frames", into(a.frames))
      .value("--video", into(a.video));
  if (a.command == "compare")
    p.value("--controllers", [&](const std::string&, const std::string& v) {
      std::stringstream ss(v);
      for (std::string c; std::getline(ss, c, ',');) {
        if (!controller_named(c))
          throw UsageError("--controllers: unknown controller '" + c + "' (expected " + controller_list() + ")");
        a.controllers.push_back(c);
      }
      if (a.controllers.empty()) throw UsageError("--controllers needs a comma-separated list");
    });
  p.positional([&](const std::string& s) {
    if (!a.file.empty()) throw UsageError("more than one scenario file ('" + a.file + "', '" + s + "')");
    a.file = s;
  });
  p.parse(argc, argv, 2);
  if (a.file.empty()) throw UsageError("missing scenario FILE");
  return a;
}

// The frames a command asks for: --frames/--video, or the scenario's render:
// section (frames into DIR/frames).
FrameRequest frame_request(const Args& a, const Scenario& sc, const fs::path& dir) {
  FrameRequest fr;
  fr.frames_dir = a.frames;
  fr.video = a.video;
  if (!fr.any() && sc.render.enabled) fr.frames_dir = (dir / "frames").string();
  fr.progress = !a.quiet;
  return fr;
}

// Runs stepped in lockstep (for side-by-side frames), each into its folder; each
// result completed by its studies (study/execute_run.hpp), then written.
// Frames that cannot be written: refused before any output folder exists.
void refuse_impossible_frames(const FrameRequest& fr) {
#ifndef TL_HAVE_RENDER
  if (fr.any()) throw InputError("this build has no renderer (configure with -DTL_ENABLE_RENDER=ON)");
#endif
  if (!fr.video.empty() && !io::find_program("ffmpeg"))  // the renderer's own words (render/src/frame_sink.cpp)
    throw InputError("render: ffmpeg is not on PATH, so no video can be written: install the Debian package 'ffmpeg', "
                     "or write PNG frames instead (--frames DIR)");
}

std::vector<RunResult> run_lockstep(const std::vector<Scenario>& scs, const std::vector<fs::path>& dirs,
                                    const std::vector<std::string>& labels, bool csv, const FrameRequest& fr) {
  refuse_impossible_frames(fr);
  std::vector<std::unique_ptr<DirRun>> runs;
  for (std::size_t i = 0; i < scs.size(); ++i) runs.push_back(std::make_unique<DirRun>(scs[i], dirs[i].string(), csv));
  std::vector<const Simulation*> sims;
  for (auto& r : runs) sims.push_back(&r->sim());
#ifdef TL_HAVE_RENDER
  std::unique_ptr<FrameRecorderApi> rec;
  if (fr.any()) rec = make_frame_recorder(fr, scs.front(), labels);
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
  std::vector<RunResult> out;
  for (auto& r : runs) {
    out.push_back(complete_result(r->sim()));
    r->finish(out.back());
  }
  return out;
}

// A run that cannot fit on its disk is refused before it starts (exit 2): the
// estimate (run/output_estimate.hpp) against statvfs's free space.
void refuse_what_cannot_fit(const std::string& what, const fs::path& where, double bytes, const std::string& fix) {
  const auto avail = free_bytes(where.string());
  if (avail && bytes > *avail)
    throw InputError(what + " may write up to about " + human_bytes(bytes) + " into " + where.string() + ", which has " +
                     human_bytes(*avail) + " free; " + fix);
}

void refuse_outputs_that_cannot_fit(const std::vector<Scenario>& scs, const fs::path& dir, bool csv, const FrameRequest& fr) {
  double bytes = 0.0;
  for (const auto& s : scs) bytes += run_output_bytes(s, csv);
  if (csv)
    refuse_what_cannot_fit("the time series (" + io::shortest(csv_rows(scs.front())) + " rows x " +
                               std::to_string(csv_columns(scs.front())) + " columns" +
                               (scs.size() > 1 ? " x " + std::to_string(scs.size()) + " runs" : "") + ")",
                           dir, bytes, "shorten sim.duration, set sim.output_rate, or run with --no-csv");
  if (!fr.frames_dir.empty())
    refuse_what_cannot_fit("the frames (" + io::shortest(std::floor(scs.front().sim.duration * scs.front().render.fps) + 1) +
                               " PNG frames of " + std::to_string(scs.front().render.width) + "x" +
                               std::to_string(scs.front().render.height) + ")",
                           fr.frames_dir, frame_bytes(scs.front()), "lower render.fps or the frame size, or shorten sim.duration");
  if (!fr.video.empty()) {
    const fs::path parent = fs::path(fr.video).parent_path();
    refuse_what_cannot_fit("the video (" + io::shortest(std::floor(scs.front().sim.duration * scs.front().render.fps) + 1) +
                               " frames of " + std::to_string(scs.front().render.width) + "x" +
                               std::to_string(scs.front().render.height) + ")",
                           parent.empty() ? fs::path(".") : parent, video_bytes(scs.front()),
                           "lower render.fps or the frame size, or shorten sim.duration");
  }
}

void report_failures(const Scenario& sc, const RunResult& r) {
  for (const auto& c : r.checks)
    if (!c.pass)
      std::cerr << c.bound.where << ": expectation failed: " << c.bound.metric << " = " << io::json_number(c.value)
                << ", bound [" << io::json_number(c.bound.min) << ", " << io::json_number(c.bound.max) << "]\n";
  if (r.status == RunStatus::NonFinite) std::cerr << sc.file << ": " << r.message << "\n";
}

int cmd_run(const Args& a, const Scenario& sc) {
  const fs::path dir = a.out.empty() ? fs::path("results") / sc.name : fs::path(a.out);
  const FrameRequest fr = frame_request(a, sc, dir);
  refuse_outputs_that_cannot_fit({sc}, dir, a.csv, fr);
  const RunResult r = run_lockstep({sc}, {dir}, {name_of(sc.controller.type)}, a.csv, fr).front();
  if (!a.quiet || r.status != RunStatus::Ok) std::cout << summary_table(sc, r);
  if (!a.quiet) std::cout << "  output: " << dir.string() << "\n";
  report_failures(sc, r);
  return static_cast<int>(r.status);
}

int cmd_compare(const Args& a, const Scenario& base) {
  const fs::path dir = a.out.empty() ? fs::path("results") / (base.name + "-compare") : fs::path(a.out);
  // Default: the scenario as written ("on") against controller.type none ("off").
  std::vector<Scenario> scs;
  std::vector<std::string> labels, subdirs;
  auto with_type = [&](ControllerType type) {
    Scenario s = base;
    s.controller.type = type;
    s.controller_rear.type = type;
    return s;
  };
  if (a.controllers.empty()) {
    scs = {base, with_type(ControllerType::None)};
    // ABS for a braking law, TCS for a traction-only one (slip_ref < 0).
    const bool tcs = base.controller.type == ControllerType::AdaptiveSmc && !base.controller.smc.slip_ref_braking;
    const std::string what = tcs ? "TCS" : "ABS";
    labels = {base.controller.type == ControllerType::None ? "as written" : what + " on (" + name_of(base.controller.type) + ")", what + " off"};
    subdirs = {"on", "off"};
  } else {
    for (const auto& c : a.controllers) {
      // A plugin is the scenario's (controller.library, params: loaded and checked by the loader).
      if (*controller_named(c) == ControllerType::Plugin && (!base.controller.plugin || (base.car() && !base.controller_rear.plugin)))
        throw InputError(base.file + ": --controllers plugin: the scenario names no plugin library for " +
                         (base.controller.plugin ? "the rear axle" : "its controller") +
                         " (expected controller.library: PATH.so with controller.type plugin or none)");
      scs.push_back(with_type(*controller_named(c)));
      labels.push_back(c);
      subdirs.push_back(c);
    }
  }
  for (std::size_t i = 1; i < scs.size(); ++i) scs[i].expect.clear();  // the bounds describe the first run
  std::vector<fs::path> dirs;
  for (const auto& s : subdirs) dirs.push_back(dir / s);
  // The comparison's folder (run/output_folder.hpp): locked, its marker
  // comparison.json and the rest of an earlier comparison removed, then each run's
  // folder; comparison.json written last.
  const FrameRequest fr = frame_request(a, base, dir);
  refuse_impossible_frames(fr);
  refuse_outputs_that_cannot_fit(scs, dir, true, fr);
  fs::create_directories(dirs.front());  // a folder that cannot be made is named as the run's (DIR/on)
  const OutputFolder folder(dir.string(), {"comparison.json", "comparison.md", "plots/"});
  const std::vector<RunResult> results = run_lockstep(scs, dirs, labels, true, fr);
  std::vector<report::ComparedRun> runs;
  for (std::size_t i = 0; i < scs.size(); ++i) runs.push_back({labels[i], subdirs[i], &scs[i], &results[i]});
  std::vector<std::string> plots;
  if (a.plots) {
    if (report::gnuplot_available()) {
      plots = report::write_comparison_plots(dir.string(), runs);
    } else {
      std::cerr << "warning: gnuplot not found, no figures written (apt-get install gnuplot-nox)\n";
    }
  }
  io::write_file_atomic((dir / "comparison.md").string(), report::comparison_markdown(runs, plots));
  io::write_file_atomic((dir / "comparison.json").string(), report::comparison_json(runs));  // the marker, last
  if (!a.quiet) {
    for (std::size_t i = 0; i < scs.size(); ++i) std::cout << summary_table(scs[i], results[i]);
    std::cout << "  report: " << (dir / "comparison.md").string() << "\n";
  }
  report_failures(scs.front(), results.front());
  for (const auto& r : results)
    if (r.status == RunStatus::NonFinite) return kExitNonFinite;
  return static_cast<int>(results.front().status);
}

}  // namespace

int run_main(int argc, char** argv) {
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "tractionlab: " << e.what() << "\n" << usage();
    return kExitBadInput;
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  Scenario sc;
  try {
    sc = load_scenario(a.file, a.overrides);
  } catch (...) {
    return report_exception("tractionlab: ");
  }
  if (a.command == "check") {
    std::cout << a.file << ": ok (" << sc.name << ")\n";
    return kExitOk;
  }
  try {
    return a.command == "run" ? cmd_run(a, sc) : cmd_compare(a, sc);
  } catch (...) {
    return report_exception("tractionlab: ");
  }
}

}  // namespace tl::cli
