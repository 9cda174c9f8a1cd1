// Slices of a sweep's runs for a cluster: --shard I/N or Slurm's array variables.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace tl::sweep {

/// A slice of the runs: index in [0, count).
struct Shard {
  long index = 0;
  long count = 1;
};
/// Parse "I/N" (0 <= I < N). Throws SweepError.
Shard parse_shard(const std::string& s);
/// From SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, if set, with SLURM_ARRAY_TASK_MIN
/// (default 0), _MAX and _STEP (default 1): slice (ID - MIN) / STEP of COUNT, for any range
/// A-B:S (throttled or not). Throws SweepError for a list that is no such range, naming the fix.
std::optional<Shard> shard_from_environment();
/// The same, but where OUT/shard-map.txt exists (written by `sweep --plan ARRAY`) the
/// task's slice is looked up in it (any array shape, lists included): its task
/// count must be SLURM_ARRAY_TASK_COUNT and the task id in it, else SweepError.
std::optional<Shard> shard_from_environment(const std::string& out);

/// Slurm's --array syntax: items "N", "A-B" or "A-B:S" joined by commas, an optional
/// "%K" throttle at the end. The task ids, sorted and unique. Throws SweepError.
std::vector<long> parse_array_spec(const std::string& s);
/// OUT/shard-map.txt
std::string shard_map_path(const std::string& out);
/// The map file: task i of the sorted ids runs slice i/N.
std::string shard_map_text(const std::string& array, const std::vector<long>& ids);
/// The runs of a shard: positions i of the sorted run list with i % count == index (round robin,
/// so that slow corners of a grid spread over the shards).
std::vector<std::size_t> shard_positions(std::size_t n_runs, const Shard& shard);

}  // namespace tl::sweep
