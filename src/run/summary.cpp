#include "tractionlab/scenario/registry.hpp"
#include "tractionlab/run/summary.hpp"

#include <iomanip>
#include <sstream>

#include "tractionlab/io/format.hpp"

namespace tl {

using io::json_number;
using io::json_string;
using io::table_number;

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Ok: return "ok";
    case RunStatus::ExpectationFailed: return "expectation_failed";
    case RunStatus::NonFinite: return "non_finite";
  }
  return "?";
}

std::string summary_json(const Scenario& sc, const RunResult& r, const std::string& run_id) {
  std::ostringstream o;
  o << "{\n";
  if (!run_id.empty()) o << "  \"run\": " << json_string(run_id) << ",\n";
  o << "  \"scenario\": " << json_string(sc.name) << ",\n";
  o << "  \"file\": " << json_string(sc.file) << ",\n";
  o << "  \"plant\": " << json_string(name_of(sc.sim.plant)) << ",\n";
  o << "  \"controller\": " << json_string(name_of(sc.controller.type)) << ",\n";
  if (sc.car()) o << "  \"controller_rear\": " << json_string(name_of(sc.controller_rear.type)) << ",\n";
  if (sc.tire.is_tir() && sc.tire.tir) {  // the .tir file and the coefficients it left at their MF defaults
    o << "  \"tire_file\": " << json_string(sc.tire.tir->name) << ",\n  \"tire_defaulted\": [";
    for (std::size_t i = 0; i < sc.tire.tir->defaulted.size(); ++i) o << (i ? ", " : "") << json_string(sc.tire.tir->defaulted[i]);
    o << "],\n";
  }
  o << "  \"status\": " << json_string(status_name(r.status)) << ",\n";
  if (!r.message.empty()) o << "  \"message\": " << json_string(r.message) << ",\n";
  o << "  \"steps\": " << r.steps << ",\n";
  for (const auto& name : metric_names()) {
    auto it = r.metrics.find(name);
    o << "  " << json_string(name) << ": " << json_number(it == r.metrics.end() ? std::nullopt : it->second) << ",\n";
  }
  o << "  \"expectations\": [";
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const auto& c = r.checks[i];
    o << (i ? ",\n" : "\n") << "    {\"metric\": " << json_string(c.bound.metric)
      << ", \"min\": " << json_number(c.bound.min) << ", \"max\": " << json_number(c.bound.max)
      << ", \"value\": " << json_number(c.value) << ", \"pass\": " << (c.pass ? "true" : "false") << "}";
  }
  o << (r.checks.empty() ? "]\n" : "\n  ]\n");
  o << "}\n";
  return o.str();
}

std::string summary_table(const Scenario& sc, const RunResult& r) {
  std::ostringstream o;
  o << sc.name << " (" << name_of(sc.sim.plant) << ", controller " << name_of(sc.controller.type) << "): " << status_name(r.status) << "\n";
  auto row = [&](const char* label, const char* key, const char* unit) {
    auto it = r.metrics.find(key);
    o << "  " << std::left << std::setw(26) << label << std::right << std::setw(10)
      << table_number(it == r.metrics.end() ? std::nullopt : it->second) << " " << unit << "\n";
  };
  row("stopping distance", "stopping_distance_m", "m");
  row("stopping time", "stopping_time_s", "s");
  row("mean deceleration", "mean_decel_mps2", "m/s^2");
  row("MFDD", "mfdd_mps2", "m/s^2");
  row("wheel lock time", "wheel_lock_time_s", "s");
  row("slip RMS error (active)", "slip_rms_error", "");
  row("slip within band", "slip_band_fraction", "");
  row("max slip", "max_slip", "");
  row("final speed", "final_speed_mps", "m/s");
  row("final time", "final_time_s", "s");
  row("mu_hat final", "mu_est_final", "");
  if (!r.message.empty()) o << "  " << r.message << "\n";
  for (const auto& c : r.checks) {
    o << "  expect " << c.bound.metric << " in [" << table_number(c.bound.min) << ", " << table_number(c.bound.max)
      << "]: " << table_number(c.value, 6) << (c.pass ? "  ok" : "  FAILED") << "\n";
  }
  return o.str();
}

}  // namespace tl
