// manifest.json: a whole sweep (scenario, axes and, for the folders store, every
// run's id, seed and values), written by every shard and read back by resume and
// merge. Two formats:
//   tractionlab-sweep/1 (--store folders): the axes and the list of every run;
//   tractionlab-sweep/2 (--store sqlite): the axes only ("store": "sqlite",
//     "runs": the count); the runs are the axes' expansion (Expansion), so the
//     file is a few hundred bytes whatever the number of runs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tractionlab/study/sweep_spec.hpp"
#include "tractionlab/study/sweep_store.hpp"

namespace tl::sweep {

/// manifest.json: the same bytes for every shard of one sweep.
std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs);
/// The same from the expansion (folders: every run listed; sqlite: the axes alone).
std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const Expansion& e, StoreKind store);

/// A sweep read back from OUT/manifest.json.
struct Manifest {
  std::string text;                 ///< the file's bytes
  std::vector<std::string> columns;
  std::vector<RunSpec> runs;        ///< /1: sorted by id; /2: empty (see run())
  std::vector<std::string> grid_keys, vary_keys;
  bool compare = false;
  StoreKind store = StoreKind::Folders;
  std::shared_ptr<const SweepSpec> spec;       ///< /2: the axes
  std::shared_ptr<const Expansion> expansion;  ///< /2: over *spec
  /// The number of runs, and run i in id order (computed for /2).
  std::size_t size() const { return expansion ? expansion->size() : runs.size(); }
  RunSpec run(std::size_t i) const { return expansion ? expansion->at(i) : runs[i]; }
};
Manifest read_manifest(const std::string& dir);

}  // namespace tl::sweep
