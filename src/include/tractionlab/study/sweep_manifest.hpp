// manifest.json: a whole sweep (scenario, axes, every run's id, seed and
// values), written by every shard and read back by resume and merge.
#pragma once

#include <string>
#include <vector>

#include "tractionlab/study/sweep_spec.hpp"

namespace tl::sweep {

/// manifest.json: the same bytes for every shard of one sweep.
std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs);

/// A sweep read back from OUT/manifest.json.
struct Manifest {
  std::string text;                 ///< the file's bytes
  std::vector<std::string> columns;
  std::vector<RunSpec> runs;        ///< sorted by id
  std::vector<std::string> grid_keys, vary_keys;
  bool compare = false;
};
Manifest read_manifest(const std::string& dir);

}  // namespace tl::sweep
