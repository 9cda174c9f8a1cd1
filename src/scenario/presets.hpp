// Private to the loader: presets are data (scenarios/presets/<kind>/<name>.yaml,
// built into the executable), or a user's own file named by its path.
#pragma once

#include "reader.hpp"

namespace tl {

struct Preset {
  std::string name;
  YAML::Node root;  ///< the preset file's mapping ({vehicle: ..., tire: ...})
};

/// The preset `n` names (kind: "vehicle" or "tire"): a built-in name, or a path
/// ending in .yaml relative to the scenario file.
Preset find_preset(const Reader& r, const YAML::Node& n, const std::string& path, const char* kind);

/// Fill `over` (the scenario's section) with the keys of `base` (the preset's
/// section) it lacks, mapping by mapping: the scenario's keys win, and keep
/// their FILE:LINE:COL.
void merge_into(YAML::Node over, const YAML::Node& base);

/// The built-in presets of a kind, for messages and `tractionlab schema`.
std::vector<std::string> preset_names(const char* kind);

}  // namespace tl
