// One run executed: the simulation, then the studies its scenario asks for (the
// adhesion utilisation: adhesion.hpp), then the writer (run/dir_run.hpp).
#pragma once

#include <string>

#include "tractionlab/sim/simulation.hpp"

namespace tl {

/// The result of a finished simulation, with k_m and epsilon (and the expectations
/// checked again) when the scenario's metrics.adhesion_utilisation asks for them:
/// 13 or 26 more simulations without ABS (peak_adhesion_without_abs).
RunResult complete_result(const Simulation& sim);

/// One whole run into DIR: DIR/timeseries.csv (if csv) and DIR/summary.json, each
/// appearing only when complete (run/dir_run.hpp: locked, cleaned, summary last).
/// Creates DIR. run_id: a sweep's run (summary.json's "run"). Returns the completed result.
RunResult execute_run(const Scenario& sc, const std::string& dir, bool csv, const std::string& run_id = "");

}  // namespace tl
