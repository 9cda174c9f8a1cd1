// Run metrics, accumulated online (memory flat in run length) and written to
// summary.json. Definitions in docs/metrics.md.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tl {

/// Every metric a scenario's `expect:` may bound, in summary.json order
/// (per-wheel metrics w{i}_... included for wheels 0..3).
const std::vector<std::string>& metric_names();

/// One metric: its name in summary.json and `expect:`, unit, definition (metric_table.cpp).
struct MetricRow {
  const char* name;
  const char* unit;
  const char* definition;
};
/// Every metric but the per-wheel lock times w0..w3_lock_time_s (which follow, kMaxWheels of them).
std::span<const MetricRow> metric_rows();
extern const char* const kWheelLockUnit;
extern const char* const kWheelLockDefinition;
/// The metrics as a Markdown table (docs/metrics.md).
std::string metrics_markdown();

/// Metric values; empty = null (e.g. no stop within the run).
using MetricValues = std::map<std::string, std::optional<double>>;

/// One wheel as the metrics see it, once per physics step.
struct WheelSample {
  double wheel_speed = 0.0;  ///< r w, m/s
  double slip = 0.0;         ///< kinematic slip, paper sign, 1
  double slip_ref = 0.0;     ///< active reference, 1
  bool active = false;       ///< a control law regulates this wheel now
  double fx = 0.0;           ///< tire force on the wheel, forward positive, N
  double mu_est = 0.0;       ///< 1
  double joint_drift = 0.0;  ///< m
  double hub_x = 0.0;        ///< hub centre in the world, x forward at the start, m
  double hub_y = 0.0;        ///< hub centre in the world, y left, m
};

/// What the metrics see once per physics step (after the step).
struct MetricSample {
  double t = 0.0;            ///< s
  double dt = 0.0;           ///< s
  double x = 0.0;            ///< m
  double y = 0.0;            ///< m, left
  double v = 0.0;            ///< forward speed, m/s
  double yaw = 0.0;          ///< rad, positive left
  double yaw_rate = 0.0;     ///< rad/s
  bool braking = false;      ///< the driver asks for braking
  double path_error = 0.0;   ///< distance from the closed-loop driver's path (line or circle), m; NaN without one
  std::vector<WheelSample> wheels;
  bool has_v_ref = false;    ///< a sensors: section: the ECU estimates the speed
  double v_ref = 0.0;        ///< the ECU's reference-speed estimate, m/s
  double v_forward = 0.0;    ///< the true forward speed it estimates (along the heading), m/s
};

class MetricAccumulator {
 public:
  MetricAccumulator(double stop_speed, double slip_band, double settle_time, int n_wheels,
                    std::optional<double> window_from = {}, std::optional<double> window_to = {},
                    double rest_settle = 0.5);
  void add(const MetricSample& s);
  bool stopped() const { return stop_time_.has_value(); }
  std::optional<double> stop_time() const { return stop_time_; }
  MetricValues values() const;

 private:
  struct Wheel {
    double lock_time = 0.0, lock_time_active = 0.0;
    bool was_active = false;
    double active_since = -1.0;
    double rest_max_speed = 0.0;
    int fx_sign_changes = 0, last_fx_sign = 0;
  };
  double stop_speed_, slip_band_, settle_time_;
  std::vector<Wheel> w_;
  bool braking_started_ = false;
  double brake_t0_ = 0.0, brake_x0_ = 0.0, brake_y0_ = 0.0, brake_v0_ = 0.0, brake_yaw0_ = 0.0;
  std::optional<double> stop_time_, stop_x_, stop_v_;
  double prev_v_ = 0.0, prev_x_ = 0.0, prev_t_ = 0.0, prev_y_ = 0.0, prev_yaw_ = 0.0;
  bool have_prev_ = false;
  std::optional<double> x80_, x10_;      // positions where v crossed 0.8 v0 and 0.1 v0 (MFDD)
  std::optional<double> t45_, t15_;      // times where v crossed 45 and 15 km/h (ECE R13-H z)
  double err2_sum_ = 0.0, err_time_ = 0.0;
  double band_time_ = 0.0, band_total_ = 0.0;
  double active_time_ = 0.0;
  double max_slip_ = 0.0, min_slip_ = 0.0;
  bool any_slip_ = false;
  double final_t_ = 0.0, final_v_ = 0.0, final_x_ = 0.0, mu_est_ = 0.0;
  double peak_decel_ = 0.0;
  double peak_yaw_rate_ = 0.0, max_heading_change_ = 0.0, max_lateral_dev_ = 0.0;
  double rest_max_speed_ = 0.0, rest_creep_ = 0.0;
  std::vector<std::array<double, 2>> rest_hub0_;  // each hub's (x, y) at the start of the rest window
  bool rest_seen_ = false;
  std::optional<double> win_from_, win_to_, win_v0_, win_v1_;
  double final_yaw_ = 0.0, final_y_ = 0.0, path_dev_ = 0.0;
  bool has_path_ = false;
  double max_drift_ = 0.0;
  double rest_settle_ = 0.5;  // s after the stop before the at-rest metrics start
  bool has_v_ref_ = false;
  double vref_max_rel_ = 0.0, vref_max_abs_ = 0.0, vref_err2_ = 0.0, vref_time_ = 0.0;
};

}  // namespace tl
