#include "tractionlab/study/sweep_manifest.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tractionlab/io/format.hpp"
#include "tractionlab/io/read_file.hpp"

namespace fs = std::filesystem;

namespace tl::sweep {

using io::json_string;

namespace {

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs) {
  std::ostringstream o;
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a64(scenario_text)));
  o << "{\n  \"format\": \"tractionlab-sweep/1\",\n";
  o << "  \"file\": " << json_string(spec.file) << ",\n";
  o << "  \"scenario_fnv1a64\": \"" << hash << "\",\n";
  o << "  \"set\": [";
  for (std::size_t i = 0; i < spec.sets.size(); ++i)
    o << (i ? ", " : "") << json_string(spec.sets[i].path + "=" + spec.sets[i].value);
  o << "],\n  \"grid\": [";
  for (std::size_t i = 0; i < spec.grid.size(); ++i) {
    o << (i ? ",\n" : "\n") << "    {\"key\": " << json_string(spec.grid[i].key) << ", \"values\": [";
    for (std::size_t k = 0; k < spec.grid[i].values.size(); ++k) o << (k ? ", " : "") << json_string(spec.grid[i].values[k]);
    o << "]}";
  }
  o << (spec.grid.empty() ? "],\n" : "\n  ],\n");
  o << "  \"samples\": " << std::max(0L, spec.samples) << ",\n";
  o << "  \"seed\": " << spec.seed << ",\n";
  o << "  \"vary\": [";
  for (std::size_t i = 0; i < spec.vary.size(); ++i)
    o << (i ? ", " : "") << "{\"key\": " << json_string(spec.vary[i].key)
      << ", \"distribution\": " << json_string(spec.vary[i].dist.spec) << "}";
  o << "],\n  \"compare\": " << (spec.compare ? "true" : "false") << ",\n";
  o << "  \"columns\": [";
  const auto cols = columns(spec);
  for (std::size_t i = 0; i < cols.size(); ++i) o << (i ? ", " : "") << json_string(cols[i]);
  o << "],\n  \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    o << (i ? ",\n" : "\n") << "    {\"id\": " << json_string(runs[i].id) << ", \"seed\": " << runs[i].seed << ", \"values\": {";
    for (std::size_t k = 0; k < runs[i].values.size(); ++k)
      o << (k ? ", " : "") << json_string(runs[i].values[k].first) << ": " << json_string(runs[i].values[k].second);
    o << "}}";
  }
  o << (runs.empty() ? "]\n" : "\n  ]\n") << "}\n";
  return o.str();
}

Manifest read_manifest(const std::string& dir) {
  const fs::path p = fs::path(dir) / "manifest.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) throw SweepError(p.string() + ": no manifest (expected a folder written by tractionlab sweep)");
  Manifest m;
  m.text = io::read_file(p.string());
  try {
    const YAML::Node root = YAML::Load(m.text);
    for (const auto& c : root["columns"]) m.columns.push_back(c.as<std::string>());
    for (const auto& g : root["grid"]) m.grid_keys.push_back(g["key"].as<std::string>());
    for (const auto& v : root["vary"]) m.vary_keys.push_back(v["key"].as<std::string>());
    m.compare = root["compare"].as<bool>();
    for (const auto& r : root["runs"]) {
      RunSpec rs;
      rs.id = r["id"].as<std::string>();
      rs.seed = r["seed"].as<std::uint64_t>();
      for (const auto& c : m.columns) rs.values.push_back({c, r["values"][c].as<std::string>()});
      m.runs.push_back(std::move(rs));
    }
  } catch (const YAML::Exception& e) {
    throw SweepError(p.string() + ": not a sweep manifest (" + e.msg + ")");
  }
  std::sort(m.runs.begin(), m.runs.end(), [](const RunSpec& x, const RunSpec& y) { return x.id < y.id; });
  return m;
}

}  // namespace tl::sweep
