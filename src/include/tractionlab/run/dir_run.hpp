// One run's folder: DIR/timeseries.csv (if csv) written as the run steps, and
// DIR/summary.json, each appearing only when complete (io/atomic_file.hpp). The
// writer only writes: the result it is given comes from the caller
// (study/execute_run.hpp completes a simulation's result with its studies).
#pragma once

#include <memory>
#include <string>

#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/sim/simulation.hpp"

namespace tl {

class DirRun {
 public:
  /// Creates DIR; the simulation writes its time series into DIR/timeseries.csv.part.
  DirRun(const Scenario& sc, const std::string& dir, bool csv);
  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }
  /// Commit the time series and write summary.json of `result`. Throws io::IoError.
  void finish(const RunResult& result);

 private:
  std::string dir_;
  std::unique_ptr<io::PendingFile> file_;
  std::unique_ptr<Simulation> sim_;
};

}  // namespace tl
