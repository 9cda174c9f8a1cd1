#include "tractionlab/scenario/registry.hpp"
#include "tractionlab/report/comparison.hpp"

#include <sstream>

#include "tractionlab/io/format.hpp"
#include "tractionlab/run/summary.hpp"

namespace tl::report {

using io::json_number;
using io::json_string;
using io::table_number;

std::string comparison_json(const std::vector<ComparedRun>& runs) {
  std::ostringstream o;
  o << "{\n  \"scenario\": " << json_string(runs.front().sc->name) << ",\n  \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i)
    o << (i ? ", " : "") << "{\"label\": " << json_string(runs[i].label) << ", \"dir\": " << json_string(runs[i].subdir)
      << ", \"controller\": " << json_string(name_of(runs[i].sc->controller.type))
      << ", \"status\": " << json_string(status_name(runs[i].result->status)) << "}";
  o << "],\n  \"metrics\": {";
  bool first = true;
  for (const auto& name : metric_names()) {
    o << (first ? "\n" : ",\n") << "    " << json_string(name) << ": {";
    const auto base = runs.back().result->metrics.at(name);
    for (std::size_t i = 0; i < runs.size(); ++i) o << (i ? ", " : "") << json_string(runs[i].label) << ": " << json_number(runs[i].result->metrics.at(name));
    if (runs.size() == 2) {
      const auto a = runs[0].result->metrics.at(name);
      std::optional<double> d;
      if (a && base) d = *a - *base;
      o << ", \"difference\": " << json_number(d);
    }
    o << "}";
    first = false;
  }
  o << "\n  }\n}\n";
  return o.str();
}

std::string comparison_markdown(const std::vector<ComparedRun>& runs, const std::vector<std::string>& plots) {
  const Scenario& sc = *runs.front().sc;
  const ComparedRun& base = runs.back();
  std::ostringstream o;
  o << "# " << sc.name << ":";
  for (std::size_t i = 0; i < runs.size(); ++i) o << (i ? " /" : "") << " " << runs[i].label;
  o << "\n\n";
  if (!sc.description.empty()) o << sc.description << "\n\n";
  o << "Plant `" << name_of(sc.sim.plant) << "` (" << name_of(sc.vehicle.model) << "), dt = " << sc.sim.dt << " s, scenario `" << sc.file << "`.";
  o << " Differences are against `" << base.label << "`.\n\n| metric |";
  for (const auto& r : runs) o << " " << r.label << " |";
  for (std::size_t i = 0; i + 1 < runs.size(); ++i) o << " " << runs[i].label << " - " << base.label << " |";
  o << "\n|---|";
  for (std::size_t i = 0; i < 2 * runs.size() - 1; ++i) o << "---:|";
  o << "\n";
  for (const auto& name : metric_names()) {
    bool any = false;
    for (const auto& r : runs) any = any || r.result->metrics.at(name).has_value();
    if (!any) continue;
    o << "| " << name << " |";
    for (const auto& r : runs) o << " " << table_number(r.result->metrics.at(name), 5) << " |";
    const auto b = base.result->metrics.at(name);
    for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
      const auto a = runs[i].result->metrics.at(name);
      std::optional<double> d;
      if (a && b) d = *a - *b;
      o << " " << table_number(d, 4) << " |";
    }
    o << "\n";
  }
  const auto& first = runs.front();
  if (!first.result->checks.empty()) {
    o << "\nExpectations of the scenario (" << first.label << "):\n\n";
    for (const auto& c : first.result->checks)
      o << "- `" << c.bound.metric << "` in [" << table_number(c.bound.min) << ", " << table_number(c.bound.max) << "]: " << table_number(c.value, 6)
        << (c.pass ? " — pass" : " — **FAILED**") << "\n";
  }
  if (!plots.empty()) {
    o << "\n## Figures\n\n";
    for (const auto& p : plots) o << "![" << p << "](" << p << ")\n\n";
  } else {
    o << "\nNo figures (gnuplot not found, or --no-plots).\n";
  }
  return o.str();
}

}  // namespace tl::report
