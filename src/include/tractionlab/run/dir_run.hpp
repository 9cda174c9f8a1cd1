// One run's folder (run/output_folder.hpp): DIR/timeseries.csv (if csv) written
// as the run steps, and DIR/summary.json, each appearing only when complete
// (io/atomic_file.hpp), summary.json last: the run's commit marker. The folder is
// locked while the run writes it, and cleaned of an earlier run's files before
// (so `run --no-csv` into a folder of an earlier run leaves no time series of
// that run). The writer only writes: the result it is given comes from the caller
// (study/execute_run.hpp completes a simulation's result with its studies).
#pragma once

#include <memory>
#include <string>

#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/run/output_folder.hpp"
#include "tractionlab/sim/simulation.hpp"

namespace tl {

class DirRun {
 public:
  /// Creates and locks DIR, removes an earlier run's files; the simulation writes
  /// its time series into DIR/timeseries.csv.part. run_id (a sweep's run): written
  /// into summary.json as "run", the identity a resumed sweep checks.
  DirRun(const Scenario& sc, const std::string& dir, bool csv, const std::string& run_id = "");
  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }
  /// Commit the time series and write summary.json of `result` (if that fails,
  /// the committed time series is removed again). Throws io::IoError.
  void finish(const RunResult& result);

  /// The files a run's folder owns, the marker first.
  static const std::vector<std::string>& owned_files();

 private:
  std::string dir_, run_id_;
  OutputFolder folder_;
  std::unique_ptr<io::PendingFile> file_;
  std::unique_ptr<Simulation> sim_;
};

}  // namespace tl
