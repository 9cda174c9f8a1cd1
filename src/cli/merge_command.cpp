// tractionlab merge DIR... [--out DIR] [--metric NAME]... [--no-plots] [--quiet]:
// shards of one sweep into one sweep.csv and its figures.
// Exit: 0 every run of the manifest has a result, 1 runs are missing, 2 bad input,
// 4 an output cannot be written, 5 internal error.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "options.hpp"
#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/report/gnuplot.hpp"
#include "tractionlab/study/sweep.hpp"

namespace fs = std::filesystem;
namespace sw = tl::sweep;

namespace tl::cli {

sw::SweepCounts write_sweep_outputs(const sw::Manifest& m, sw::RowSource& rows, const fs::path& out, bool plots,
                                    const std::vector<std::string>& metrics, bool quiet) {
  const sw::SweepCounts c = sw::write_sweep_csv(rows, (out / "sweep.csv").string());  // streamed: no row held
  if (!quiet) std::cout << "  table: " << (out / "sweep.csv").string() << " (" << c.rows << " runs)\n";
  if (!plots) return c;
  if (!report::gnuplot_available()) {
    std::cerr << "warning: gnuplot not found, no figures written (apt-get install gnuplot-nox)\n";
    return c;
  }
  const auto files = sw::write_sweep_plots(m, rows, (out / "plots").string(), metrics);
  if (!quiet)
    for (const auto& f : files) std::cout << "  figure: " << (out / "plots" / f).string() << "\n";
  return c;
}

int merge_main(int argc, char** argv) {
  const std::string prefix = "tractionlab merge: ";
  std::vector<std::string> dirs, metrics;
  std::string out;
  bool plots = true, quiet = false;
  try {
    OptionParser p(" for merge");
    p.value("--out", [&](const std::string&, const std::string& v) { out = v; })
        .value("--metric", [&](const std::string&, const std::string& v) { metrics.push_back(v); })
        .flag("--no-plots", [&] { plots = false; })
        .flag("--quiet", [&] { quiet = true; })
        .positional([&](const std::string& s) { dirs.push_back(s); });
    p.parse(argc, argv, 2);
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
    if (!fs::is_regular_file(od / "manifest.json", ec))
      io::write_file_atomic((od / "manifest.json").string(), m.text, io::Writers::Shared);
    else if (sw::read_manifest(out).text != m.text)
      throw sw::SweepError(out + " holds a different sweep (manifest.json differs)");
    sw::RowSource rows(m, dirs);  // the shard databases checked here (exit 2 if foreign or corrupt)
    const sw::SweepCounts c = write_sweep_outputs(m, rows, od, plots, metrics, quiet);
    if (!quiet) std::cout << "merge: " << c.rows << " runs, " << c.not_ok << " not ok, " << c.missing << " missing\n";
    if (c.missing) {
      std::cerr << prefix << c.missing << " runs have no result yet (status missing in sweep.csv)\n";
      return kExitExpectationFailed;
    }
    return kExitOk;
  } catch (...) {
    return report_exception(prefix);
  }
}

}  // namespace tl::cli
