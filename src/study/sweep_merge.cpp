#include "tractionlab/study/sweep_merge.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "sweep_text.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/sim/metrics.hpp"

namespace fs = std::filesystem;

namespace tl::sweep {

using detail::one_line;

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

}  // namespace

std::vector<MergedRow> collect(const Manifest& m, const std::vector<std::string>& dirs) {
  std::vector<MergedRow> rows;
  for (const auto& r : m.runs) {
    MergedRow row;
    row.run = r;
    row.status = "missing";
    for (const auto& d : dirs) {
      const fs::path rd = fs::path(d) / "runs" / r.id;
      std::error_code ec;
      if (fs::is_regular_file(rd / "summary.json", ec)) {
        try {
          const YAML::Node s = YAML::Load(io::read_file((rd / "summary.json").string()));
          if (s.IsMap() && s["run"] && s["run"].IsScalar() && s["run"].Scalar() != r.id) {  // copied from another run's folder
            row.status = "error";
            row.error = (rd / "summary.json").string() + ": the summary of run " + s["run"].Scalar() + ", not of " + r.id;
            break;
          }
          row.status = s["status"].as<std::string>();
          if (s["message"]) row.error = one_line(s["message"].as<std::string>());
          for (const auto& c : s["expectations"]) {
            if (c["pass"].as<bool>()) continue;
            auto txt = [](const YAML::Node& v) { return v.IsNull() ? std::string("null") : v.Scalar(); };
            row.error += (row.error.empty() ? "" : "; ") + std::string("expectation failed: ") + c["metric"].Scalar() +
                         " = " + txt(c["value"]) + ", bound [" + txt(c["min"]) + ", " + txt(c["max"]) + "]";
          }
          for (const auto& name : metric_names()) {
            const YAML::Node v = s[name];
            row.metrics[name] = (!v || v.IsNull()) ? "" : v.Scalar();
          }
        } catch (const YAML::Exception& e) {
          row.status = "error";
          row.error = (rd / "summary.json").string() + ": unreadable (" + e.msg + ")";
        } catch (const io::IoError& e) {
          row.status = "error";
          row.error = e.what();
        }
        break;
      }
      if (fs::is_regular_file(rd / "error.txt", ec)) {
        row.status = "error";
        try {
          row.error = one_line(io::read_file((rd / "error.txt").string()));
        } catch (const io::IoError& e) {
          row.error = e.what();
        }
        break;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string sweep_csv(const Manifest& m, const std::vector<MergedRow>& rows) {
  std::string o = "id,seed";
  for (const auto& c : m.columns) o += "," + csv_field(c);
  o += ",status,error";
  for (const auto& name : metric_names()) o += "," + name;
  o += "\n";
  for (const auto& r : rows) {
    o += csv_field(r.run.id) + "," + std::to_string(r.run.seed);
    for (const auto& [k, v] : r.run.values) o += "," + csv_field(v);
    o += "," + r.status + "," + csv_field(r.error);
    for (const auto& name : metric_names()) {
      auto it = r.metrics.find(name);
      o += "," + (it == r.metrics.end() ? std::string() : it->second);
    }
    o += "\n";
  }
  return o;
}

}  // namespace tl::sweep
