// The results of a sweep collected from one or more folders into sweep.csv.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tractionlab/sim/simulation.hpp"
#include "tractionlab/study/sweep_manifest.hpp"

namespace tl::sweep {

/// One row of sweep.csv: a run of the manifest and what its folder (or store) holds.
struct MergedRow {
  RunSpec run;
  std::string status;  ///< ok, expectation_failed, non_finite (summary.json); error (error.txt); missing
  std::string error;   ///< summary's message or error.txt, one line
  std::map<std::string, std::string> metrics;  ///< metric -> number as summary.json printed it ("" for null)
};

/// A completed run's result as the store keeps it: status, the one-line error
/// (message and failed expectations, as sweep.csv shows them) and the metrics.
StoredResult stored_result(const RunResult& r);

/// The rows of a sweep in id order, read one at a time from the run folders
/// (/1) or the shard databases (/2) of dirs: memory does not grow with the runs.
/// Any number of passes (for_each). The first dir holding a run's result wins
/// (a database: a result before an error).
class RowSource {
 public:
  RowSource(const Manifest& m, std::vector<std::string> dirs);
  ~RowSource();
  /// Each run of the manifest, in order. with_metrics false: the store's rows without
  /// their metrics' text (the id, values, status and error as with it): a count's pass.
  void for_each(const std::function<void(const MergedRow&)>& f, bool with_metrics = true);
  const Manifest& manifest() const { return m_; }

 private:
  const Manifest& m_;
  std::vector<std::string> dirs_;
  std::unique_ptr<StoreReader> reader_;
};

/// The runs of one manifest found in any of dirs, sorted by id (RowSource in a vector).
std::vector<MergedRow> collect(const Manifest& m, const std::vector<std::string>& dirs);

/// sweep.csv: id, seed, the varied columns, status, error, every metric of metric_names().
std::string sweep_csv(const Manifest& m, const std::vector<MergedRow>& rows);

struct SweepCounts {
  std::size_t rows = 0, missing = 0, not_ok = 0;  ///< not_ok: any status but ok and missing
};
/// Count the rows by status (one pass).
SweepCounts count_rows(RowSource& src);
/// Stream sweep.csv into PATH (atomically, several writers allowed), the same bytes as sweep_csv.
SweepCounts write_sweep_csv(RowSource& src, const std::string& path);

}  // namespace tl::sweep
