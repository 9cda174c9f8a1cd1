// The results of a sweep collected from one or more folders into sweep.csv.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tractionlab/study/sweep_manifest.hpp"

namespace tl::sweep {

/// One row of sweep.csv: a run of the manifest and what its folder holds.
struct MergedRow {
  RunSpec run;
  std::string status;  ///< ok, expectation_failed, non_finite (summary.json); error (error.txt); missing
  std::string error;   ///< summary's message or error.txt, one line
  std::map<std::string, std::string> metrics;  ///< metric -> number as summary.json printed it ("" for null)
};

/// The runs of one manifest found in any of dirs (the first dir holding a run's result wins), sorted by id.
std::vector<MergedRow> collect(const Manifest& m, const std::vector<std::string>& dirs);

/// sweep.csv: id, seed, the varied columns, status, error, every metric of metric_names().
std::string sweep_csv(const Manifest& m, const std::vector<MergedRow>& rows);

}  // namespace tl::sweep
