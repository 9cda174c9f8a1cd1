#include "presets.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace tl {

extern const std::pair<const char*, const char*> kBuiltinPresets[];
extern const unsigned kBuiltinPresetCount;

namespace {

YAML::Node parse_preset(const std::string& text, const std::string& where) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(where + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": not valid YAML: " + e.msg + " (expected a preset: a mapping with a vehicle or tire section)");
  }
}

}  // namespace

std::vector<std::string> preset_names(const char* kind) {
  std::vector<std::string> out;
  const std::string prefix = std::string(kind) + "/";
  for (unsigned i = 0; i < kBuiltinPresetCount; ++i) {
    const std::string k = kBuiltinPresets[i].first;
    if (k.rfind(prefix, 0) == 0) out.push_back(k.substr(prefix.size()));
  }
  return out;
}

Preset find_preset(const Reader& r, const YAML::Node& n, const std::string& path, const char* kind) {
  const std::string name = r.string(n, path);
  Preset p;
  p.name = name;
  const bool is_file = name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0;
  if (is_file) {
    const std::filesystem::path f = std::filesystem::path(r.file()).parent_path() / name;
    std::ifstream in(f, std::ios::binary);
    if (!in) r.fail(n, path, "cannot open the preset file '" + f.string() + "' (expected a path relative to the scenario file)");
    std::stringstream ss;
    ss << in.rdbuf();
    p.root = parse_preset(ss.str(), f.string());
  } else {
    const std::string key = std::string(kind) + "/" + name;
    bool found = false;
    for (unsigned i = 0; i < kBuiltinPresetCount; ++i)
      if (key == kBuiltinPresets[i].first) {
        p.root = parse_preset(kBuiltinPresets[i].second, "preset " + key);
        found = true;
      }
    if (!found) r.fail(n, path, "unknown " + path + " '" + name + "' (expected one of: " + join(preset_names(kind)) + ", or a .yaml file)");
  }
  if (!p.root.IsMap() || !p.root[kind] || !p.root[kind].IsMap())
    r.fail(n, path, "the preset '" + name + "' has no '" + kind + "' mapping (expected " + kind + ": {...})");
  return p;
}

void merge_into(YAML::Node over, const YAML::Node& base) {
  if (!over.IsMap() || !base.IsMap()) return;
  for (auto it = base.begin(); it != base.end(); ++it) {
    const std::string key = it->first.Scalar();
    const YAML::Node cur = static_cast<const YAML::Node&>(over)[key];
    if (!cur) over[key] = it->second;
    else if (cur.IsMap() && it->second.IsMap()) merge_into(over[key], it->second);
  }
}

}  // namespace tl
