// Running a sweep's runs in worker processes, each run into OUT/runs/<id>/.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "tractionlab/study/sweep_spec.hpp"

namespace tl::sweep {

struct ExecOptions {
  int jobs = 1;        ///< processes at once
  bool csv = false;    ///< keep each run's timeseries.csv
  /// Called after every finished run: done (this invocation), total (this invocation), failed so far, id.
  std::function<void(std::size_t done, std::size_t total, std::size_t failed, const std::string& id)> progress;
};

struct ExecReport {
  std::size_t skipped = 0;   ///< already complete (resume)
  std::size_t ran = 0;
  std::size_t failed = 0;    ///< ended without a summary (error.txt written)
  std::size_t busy = 0;      ///< left to another process writing its folder (locked: run/output_folder.hpp)
};

/// Is OUT/runs/<id> complete: a summary.json that parses and names this run ("run": id)?
bool run_complete(const std::string& out, const std::string& id);

/// Run these runs (skipping complete ones) in up to jobs child processes (fork: Bullet's
/// profiler is global state, so runs never share a process). A child that throws or dies
/// leaves OUT/runs/<id>/error.txt; the others go on.
ExecReport execute(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs,
                   const std::vector<std::size_t>& positions, const std::string& out, const ExecOptions& opt);

}  // namespace tl::sweep
