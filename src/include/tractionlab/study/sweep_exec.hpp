// Running a sweep's runs in worker processes: the runs of one shard, first
// checked (each run's scenario loaded and validated, its output estimated) by the
// workers in parallel, then run by the same workers, each result into the store
// (sweep_store.hpp): OUT/runs/<id>/ (folders) or the shard's database (sqlite).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tractionlab/study/sweep_shard.hpp"
#include "tractionlab/study/sweep_spec.hpp"
#include "tractionlab/study/sweep_store.hpp"

namespace tl::sweep {

struct ExecOptions {
  int jobs = 1;        ///< processes at once
  bool csv = false;    ///< keep each run's timeseries.csv
  StoreKind store = StoreKind::Folders;
  /// Called after every finished run: done (this invocation), total (this invocation), failed so far, id.
  std::function<void(std::size_t done, std::size_t total, std::size_t failed, const std::string& id)> progress;
};

struct ExecReport {
  std::size_t skipped = 0;   ///< already complete (resume)
  std::size_t ran = 0;
  std::size_t failed = 0;    ///< ended without a result (folders: error.txt written; sqlite: status error)
  std::size_t busy = 0;      ///< left to another process writing its folder (locked: run/output_folder.hpp)
};

/// Is OUT/runs/<id> complete: a summary.json that parses and names this run ("run": id)?
bool run_complete(const std::string& out, const std::string& id);

/// What the check of a shard's runs found.
struct CheckReport {
  std::size_t todo = 0;   ///< runs to run
  std::size_t done = 0;   ///< already complete (resume)
  double bytes = 0.0;     ///< what the runs to run may write (each run's own scenario: run/output_estimate.hpp)
};

/// The worker processes of one sweep invocation over the positions of one shard
/// (fork: Bullet's profiler is global state, so runs never share a process with
/// the sweep; one worker runs one run after another). A run that throws or dies
/// is recorded as failed; the others go on.
class Executor {
 public:
  /// expansion must outlive the executor (and refer to spec).
  Executor(const SweepSpec& spec, const std::string& scenario_text, const Expansion& expansion, const Shard& shard,
           const std::string& out, const ExecOptions& opt);
  ~Executor();  ///< ends and reaps the workers
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Check every run of the shard not yet complete (store: the shard's database,
  /// sqlite, if it exists). Throws SweepError "sweep run <id>: ..." for the first
  /// bad run in id order; nothing is written.
  CheckReport check(ShardStore* store);
  /// Run the runs not yet complete (store: required for sqlite).
  ExecReport run(ShardStore* store);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tl::sweep
