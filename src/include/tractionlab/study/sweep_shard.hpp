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
/// The runs of a shard: positions i of the sorted run list with i % count == index (round robin,
/// so that slow corners of a grid spread over the shards).
std::vector<std::size_t> shard_positions(std::size_t n_runs, const Shard& shard);

}  // namespace tl::sweep
