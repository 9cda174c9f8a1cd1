// The figures of a sweep (gnuplot, report/gnuplot.hpp).
#pragma once

#include <string>
#include <vector>

#include "tractionlab/study/sweep_merge.hpp"

namespace tl::sweep {

/// gnuplot figures into plots_dir: for each metric a heatmap over the first two grid keys (on,
/// off and on - off side by side with compare), a line over a single grid key, and histograms
/// for Monte Carlo samples. Means over the other axes. Two passes over the rows (none held).
/// Returns the written files (names in plots_dir); throws io::IoError if gnuplot fails.
std::vector<std::string> write_sweep_plots(const Manifest& m, RowSource& rows,
                                           const std::string& plots_dir, const std::vector<std::string>& metrics);

}  // namespace tl::sweep
