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

namespace {

// Everything before the run list (identical in /1 and /2 but for the format).
void write_head(std::ostream& o, const SweepSpec& spec, const std::string& scenario_text, const char* format) {
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a64(scenario_text)));
  o << "{\n  \"format\": \"" << format << "\",\n";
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
  o << "],\n";
}

void write_run(std::ostream& o, const RunSpec& r, bool first) {
  o << (first ? "\n" : ",\n") << "    {\"id\": " << json_string(r.id) << ", \"seed\": " << r.seed << ", \"values\": {";
  for (std::size_t k = 0; k < r.values.size(); ++k)
    o << (k ? ", " : "") << json_string(r.values[k].first) << ": " << json_string(r.values[k].second);
  o << "}}";
}

}  // namespace

std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs) {
  std::ostringstream o;
  write_head(o, spec, scenario_text, "tractionlab-sweep/1");
  o << "  \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i) write_run(o, runs[i], i == 0);
  o << (runs.empty() ? "]\n" : "\n  ]\n") << "}\n";
  return o.str();
}

std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const Expansion& e, StoreKind store) {
  std::ostringstream o;
  if (store == StoreKind::Sqlite) {
    write_head(o, spec, scenario_text, "tractionlab-sweep/2");
    o << "  \"store\": \"sqlite\",\n  \"runs\": " << e.size() << "\n}\n";
    return o.str();
  }
  write_head(o, spec, scenario_text, "tractionlab-sweep/1");
  o << "  \"runs\": [";
  for (std::size_t i = 0; i < e.size(); ++i) write_run(o, e.at(i), i == 0);
  o << (e.size() == 0 ? "]\n" : "\n  ]\n") << "}\n";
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
    const std::string format = root["format"] ? root["format"].as<std::string>() : "";
    if (format == "tractionlab-sweep/2") {
      // The axes alone: the runs are their expansion (the same code that wrote them).
      auto spec = std::make_shared<SweepSpec>();
      spec->file = root["file"].as<std::string>();
      for (const auto& g : root["grid"]) {
        GridAxis a;
        a.key = g["key"].as<std::string>();
        for (const auto& v : g["values"]) a.values.push_back(v.as<std::string>());
        spec->grid.push_back(std::move(a));
      }
      spec->samples = root["samples"].as<long>();
      if (spec->samples == 0) spec->samples = -1;
      spec->seed = root["seed"].as<std::uint64_t>();
      for (const auto& v : root["vary"])
        spec->vary.push_back(parse_vary(v["key"].as<std::string>() + "=" + v["distribution"].as<std::string>()));
      spec->compare = m.compare;
      m.store = StoreKind::Sqlite;
      m.expansion = std::make_shared<Expansion>(*spec);
      m.spec = std::move(spec);
      if (root["runs"].as<std::size_t>() != m.expansion->size())
        throw SweepError(p.string() + ": not a sweep manifest (it says " + root["runs"].as<std::string>() + " runs, its axes give " +
                         std::to_string(m.expansion->size()) + ")");
      if (columns(*m.spec) != m.columns) throw SweepError(p.string() + ": not a sweep manifest (its columns do not match its axes)");
      return m;
    }
    if (format != "tractionlab-sweep/1") throw SweepError(p.string() + ": not a sweep manifest (format '" + format + "', expected tractionlab-sweep/1 or /2)");
    for (const auto& r : root["runs"]) {
      RunSpec rs;
      rs.id = r["id"].as<std::string>();
      rs.seed = r["seed"].as<std::uint64_t>();
      for (const auto& c : m.columns) rs.values.push_back({c, r["values"][c].as<std::string>()});
      m.runs.push_back(std::move(rs));
    }
  } catch (const YAML::Exception& e) {
    throw SweepError(p.string() + ": not a sweep manifest (" + e.msg + ")");
  } catch (const SweepError& e) {
    const std::string w = e.what();
    if (w.rfind(p.string(), 0) == 0) throw;
    throw SweepError(p.string() + ": not a sweep manifest (" + w + ")");
  }
  std::sort(m.runs.begin(), m.runs.end(), [](const RunSpec& x, const RunSpec& y) { return x.id < y.id; });
  return m;
}

}  // namespace tl::sweep
