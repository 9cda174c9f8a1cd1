// The low-speed hold, shared by adaptive_smc (`hold_speed`) and the baselines rule_based and
// bang_bang (`hold_speed`; docs/controller.md, "Low-speed hold"; docs/brakes.md, "The baselines
// through real sensing"). Below the speed where a 48-tooth ring's edge period exceeds a third
// of the wheel-tire mode's period the sensed slip is aliased; a law then stops modulating on
// it and holds a fraction of the brake it learned while it could see.
#pragma once

#include <algorithm>

namespace tl::ctrl {

/// The learned mean brake, N m: an exponential mean of the brake a law commands while it
/// modulates, time constant `window` (s); the first sample starts it.
inline void hold_learn(double& mean, double brake, double dt, double window) {
  const double a = std::min(dt / window, 1.0);
  mean = mean > 0.0 ? mean + a * (brake - mean) : brake;
}

/// Latches `holding` on the first tick with v* below `hold_speed` (m/s) once a mean brake has
/// been learned (a law that has commanded no brake yet keeps modulating) and the law is `ready`
/// (the baselines: the wheel back on the stable side, so the held brake is not applied to a
/// wheel already deep in slip); returns it.
inline bool hold_engaged(bool& holding, double mean, double vstar, double hold_speed, bool ready = true) {
  if (!holding && vstar < hold_speed && mean > 0.0 && ready) holding = true;
  return holding;
}

}  // namespace tl::ctrl

namespace tl::ctrl {

/// The held brake, N m: `fraction` times the learned mean. While holding, a sensed slip s above
/// `deep` (1) dumps (0 N m) and lowers the mean by `fraction` once, and the dump lasts until s
/// is back under `stable`: a held brake above what the tire gives (a load or a friction the
/// mean did not see) is seen as a wheel running into slip, and is stepped down. The baselines
/// dump above 2 lambda (2 s_ref) until under lambda; adaptive_smc with `hold_release_slip` uses
/// that one slip for both edges.
inline double held_brake(double& mean, bool& dumping, double fraction, double s, double deep, double stable) {
  if (!dumping && s > deep) {
    dumping = true;
    mean *= fraction;
  } else if (dumping && s < stable) {
    dumping = false;
  }
  return dumping ? 0.0 : fraction * mean;
}

}  // namespace tl::ctrl
