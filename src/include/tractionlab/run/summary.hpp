// What one run reports: summary.json and the short table printed after it.
#pragma once

#include <string>

#include "tractionlab/sim/simulation.hpp"

namespace tl {

/// "ok", "expectation_failed", "non_finite" (summary.json's status).
const char* status_name(RunStatus s);

/// summary.json for one run; with a run_id (a sweep's run) its first key is "run".
std::string summary_json(const Scenario& sc, const RunResult& r, const std::string& run_id = "");

/// The short table printed after a run.
std::string summary_table(const Scenario& sc, const RunResult& r);

}  // namespace tl
