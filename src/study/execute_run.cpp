#include "tractionlab/study/execute_run.hpp"

#include "tractionlab/run/dir_run.hpp"
#include "tractionlab/study/adhesion.hpp"

namespace tl {

RunResult complete_result(const Simulation& sim) {
  RunResult r = sim.result();
  const Scenario& sc = sim.scenario();
  if (sc.metrics.adhesion_utilisation && r.status != RunStatus::NonFinite) {
    const auto z = r.metrics["z_al"];
    const Adhesion a = peak_adhesion_without_abs(sc, z);
    r.metrics["k_m"] = a.k_m;
    if (z && a.k_m && *a.k_m > 0.0) r.metrics["epsilon"] = *z / *a.k_m;
    r.checks = check_expectations(sc, r.metrics);
    r.status = RunStatus::Ok;
    for (const auto& c : r.checks)
      if (!c.pass) r.status = RunStatus::ExpectationFailed;
  }
  return r;
}

RunResult execute_run(const Scenario& sc, const std::string& dir, bool csv, const std::string& run_id) {
  DirRun run(sc, dir, csv, run_id);
  run.sim().run();
  const RunResult r = complete_result(run.sim());
  run.finish(r);
  return r;
}

}  // namespace tl
