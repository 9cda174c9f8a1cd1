// The report of `compare`: the runs' metrics side by side (comparison.json,
// comparison.md) and their time series drawn over each other (plots/*.png).
#pragma once

#include <string>
#include <vector>

#include "tractionlab/sim/simulation.hpp"

namespace tl::report {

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
/// throws io::IoError if gnuplot fails (report/gnuplot.hpp).
std::vector<std::string> write_comparison_plots(const std::string& dir, const std::vector<ComparedRun>& runs);

}  // namespace tl::report
