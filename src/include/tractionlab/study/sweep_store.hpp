// Where a sweep keeps its results (`sweep --store folders|sqlite`, README "Sweeps",
// docs/output-folders.md):
//   folders (the default): OUT/runs/<id>/summary.json, a folder and a file a run;
//   sqlite: OUT/store/shard-<I>-of-<N>.sqlite, one SQLite database a shard (written
//           by that shard's sweep process alone, WAL journal, exclusive locking so
//           no shared-memory file is needed on a network file system), one row a
//           run in table `runs`; time series only with --csv, still per run
//           (OUT/runs/<id>/timeseries.csv).
// A database is this sweep's if its PRAGMA application_id is kStoreApplicationId
// and its meta table holds the same manifest.json; anything else (not SQLite,
// corrupt, another sweep's) is refused with the file named (SweepError, exit 2).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tractionlab/study/sweep_spec.hpp"

namespace tl::sweep {

enum class StoreKind { Folders, Sqlite };
/// "folders" or "sqlite" (throws SweepError naming --store).
StoreKind parse_store(const std::string& s);

/// 'TLSW': PRAGMA application_id of a sweep's shard database.
inline constexpr std::int32_t kStoreApplicationId = 0x544C5357;

/// What the store keeps of a run after its id, seed and values.
struct StoredResult {
  std::string status;  ///< ok, expectation_failed, non_finite, or error (the run has no result)
  std::string error;   ///< one line: the run's message and failed expectations, or why it has no result
  std::vector<std::optional<double>> metrics;  ///< metric_names() order; empty optional: null
};

/// Encode / decode a result for the worker's pipe.
std::string encode_result(const StoredResult& r);
StoredResult decode_result(const std::string& bytes);

/// OUT/store/shard-<I>-of-<N>.sqlite
std::string shard_store_path(const std::string& out, long index, long count);

/// One shard's database, written by one process (the sweep of that shard).
class ShardStore {
 public:
  /// Open PATH if it exists (nullptr if not): it must be this sweep's (manifest);
  /// throws SweepError naming the file otherwise, StoreBusy if another process has it.
  static std::unique_ptr<ShardStore> open_existing(const std::string& path, const std::string& manifest);
  /// Open or create PATH (its folder must exist) for this sweep, with these value columns.
  static std::unique_ptr<ShardStore> open_or_create(const std::string& path, const std::string& manifest,
                                                    const std::vector<std::string>& columns);
  ~ShardStore();
  ShardStore(const ShardStore&) = delete;
  ShardStore& operator=(const ShardStore&) = delete;

  /// Does the store hold a result of position pos (any status but error)?
  bool done(std::size_t pos);
  /// Record a run (replacing an earlier error of it). Rows are committed in batches
  /// (256 rows or 0.5 s, and by flush() and the destructor): a crash loses at most
  /// the open batch, whose runs are then redone on resume.
  void put(std::size_t pos, const RunSpec& run, const StoredResult& r);
  void flush();
  const std::string& path() const { return path_; }

  struct Impl;

 private:
  explicit ShardStore(std::string path);
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

/// Another process holds a shard's database (a task of the same shard still running).
class StoreBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the rows of every shard database under DIR/store/ in position order.
class StoreReader {
 public:
  /// Every *.sqlite of each DIR/store (sorted by name), checked against the manifest
  /// (SweepError naming the file if foreign or corrupt). A database another process
  /// is writing is skipped with a warning on stderr (its runs count as missing).
  StoreReader(const std::vector<std::string>& dirs, const std::string& manifest);
  ~StoreReader();
  StoreReader(const StoreReader&) = delete;
  StoreReader& operator=(const StoreReader&) = delete;
  /// Positions must be asked in increasing order (each pass from 0: rewind()).
  /// The result of pos (a result before an error, the first database first), or nothing.
  /// `id` is the run's id: a row holding another id is reported as an error.
  std::optional<StoredResult> get(std::size_t pos, const std::string& id);
  void rewind();
  std::size_t databases() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tl::sweep
