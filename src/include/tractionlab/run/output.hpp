// Writers: summary.json, the comparison report, gnuplot figures, and files
// that appear only when complete (written to a temporary name, then renamed).
#pragma once

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "tractionlab/sim/simulation.hpp"

namespace tl {

/// summary.json for one run.
std::string summary_json(const Scenario& sc, const RunResult& r);

/// The short table printed after a run.
std::string summary_table(const Scenario& sc, const RunResult& r);

/// Write a whole file: to PATH.part, then rename over PATH.
void write_file_atomic(const std::string& path, const std::string& content);

/// A file written as it runs under PATH.part, renamed to PATH by commit();
/// removed if destroyed uncommitted (so a crash leaves no file looking complete).
class PendingFile {
 public:
  explicit PendingFile(std::string path);
  ~PendingFile();
  std::ostream& stream() { return out_; }
  void commit();

 private:
  std::string path_;
  std::ofstream out_;
  std::string buffer_;
  bool committed_ = false;
};

/// One whole run into DIR: DIR/timeseries.csv (if csv) and DIR/summary.json,
/// each appearing only when complete. Creates DIR.
RunResult run_to_dir(const Scenario& sc, const std::string& dir, bool csv);

/// The same, stepped by the caller (frames, lockstep comparisons).
class DirRun {
 public:
  DirRun(const Scenario& sc, const std::string& dir, bool csv);
  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }
  /// Commit the time series and write summary.json; returns the result.
  RunResult finish();

 private:
  std::string dir_;
  std::unique_ptr<PendingFile> file_;
  std::unique_ptr<Simulation> sim_;
};

/// One run of a comparison: its label (column), subfolder of the comparison
/// folder, scenario and result.
struct ComparedRun {
  std::string label;
  std::string subdir;
  const Scenario* sc = nullptr;
  const RunResult* result = nullptr;
};

/// comparison.json and comparison.md for `compare`: metrics side by side, and
/// the difference of each run against the last one (the baseline).
std::string comparison_json(const std::vector<ComparedRun>& runs);
std::string comparison_markdown(const std::vector<ComparedRun>& runs, const std::vector<std::string>& plots);

/// gnuplot figures from DIR/<subdir>/timeseries.csv of each run into DIR/plots/*.png
/// (per wheel for the car). Returns the written file names (relative to DIR);
/// throws std::runtime_error if gnuplot fails.
std::vector<std::string> write_comparison_plots(const std::string& dir, const std::vector<ComparedRun>& runs);
bool gnuplot_available();

/// Format a metric value for JSON (null for empty; shortest round-trip number).
std::string json_number(const std::optional<double>& v);
std::string json_string(const std::string& s);

}  // namespace tl
