#include "tractionlab/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace tl {
namespace {
constexpr double kFxChatter = 1.0;   // N: sign changes of F_x above this count as chatter
constexpr double kVrefMinSpeed = 5.0 / 3.6;  // m/s: the reference-speed error is measured above 5 km/h
constexpr int kMaxWheels = 4;
}  // namespace

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& row : metric_rows()) n.push_back(row.name);
    for (int i = 0; i < kMaxWheels; ++i) n.push_back("w" + std::to_string(i) + "_lock_time_s");
    return n;
  }();
  return names;
}

std::string metrics_markdown() {
  std::string o = "| key | unit | definition |\n|---|---|---|\n";
  auto line = [&](const std::string& k, const char* u, const char* d) { o += "| `" + k + "` | " + u + " | " + d + " |\n"; };
  for (const auto& row : metric_rows()) line(row.name, row.unit, row.definition);
  for (int i = 0; i < kMaxWheels; ++i) line("w" + std::to_string(i) + "_lock_time_s", kWheelLockUnit, kWheelLockDefinition);
  return o;
}

MetricAccumulator::MetricAccumulator(double stop_speed, double slip_band, double settle_time, int n_wheels,
                                     std::optional<double> window_from, std::optional<double> window_to,
                                     double rest_settle)
    : stop_speed_(stop_speed),
      slip_band_(slip_band),
      settle_time_(settle_time),
      w_(static_cast<std::size_t>(n_wheels)),
      win_from_(window_from),
      win_to_(window_to),
      rest_settle_(rest_settle) {}

void MetricAccumulator::add(const MetricSample& s) {
  final_t_ = s.t;
  final_v_ = s.v;
  final_x_ = s.x;
  final_yaw_ = s.yaw;
  final_y_ = s.y;
  if (std::isfinite(s.path_error)) {
    has_path_ = true;
    path_dev_ = std::max(path_dev_, std::abs(s.path_error));
  }
  if (win_from_ && !win_v0_ && s.t >= *win_from_ - 1e-12) win_v0_ = s.v;
  if (win_to_ && !win_v1_ && s.t >= *win_to_ - 1e-12) win_v1_ = s.v;
  if (!s.wheels.empty()) mu_est_ = s.wheels[0].mu_est;
  if (!braking_started_ && s.braking) {
    braking_started_ = true;
    brake_t0_ = have_prev_ ? prev_t_ : s.t - s.dt;
    brake_x0_ = have_prev_ ? prev_x_ : s.x;
    brake_v0_ = have_prev_ ? prev_v_ : s.v;
    brake_y0_ = have_prev_ ? prev_y_ : s.y;
    brake_yaw0_ = have_prev_ ? prev_yaw_ : s.yaw;
  }
  auto crossing_t = [&](double level, std::optional<double>& at) {
    if (!at && prev_v_ > level && s.v <= level) at = prev_t_ + (s.t - prev_t_) * (prev_v_ - level) / (prev_v_ - s.v);
  };
  auto crossing_x = [&](double level, std::optional<double>& at) {
    if (!at && prev_v_ > level && s.v <= level) at = prev_x_ + (s.x - prev_x_) * (prev_v_ - level) / (prev_v_ - s.v);
  };
  if (braking_started_ && have_prev_ && !stop_time_) {
    crossing_x(0.8 * brake_v0_, x80_);
    crossing_x(0.1 * brake_v0_, x10_);
    crossing_t(45.0 / 3.6, t45_);
    crossing_t(15.0 / 3.6, t15_);
    peak_decel_ = std::max(peak_decel_, -(s.v - prev_v_) / s.dt);
    max_heading_change_ = std::max(max_heading_change_, std::abs(s.yaw - brake_yaw0_));
    max_lateral_dev_ = std::max(max_lateral_dev_, std::abs(s.y - brake_y0_));
    if (s.v < stop_speed_) {
      stop_time_ = s.t;
      stop_x_ = s.x;
      stop_v_ = s.v;
    }
  }
  const bool moving = std::abs(s.v) > stop_speed_ && !stop_time_;
  if (moving) peak_yaw_rate_ = std::max(peak_yaw_rate_, std::abs(s.yaw_rate));
  bool any_active = false;
  for (std::size_t i = 0; i < s.wheels.size() && i < w_.size(); ++i) {
    const WheelSample& ws = s.wheels[i];
    Wheel& w = w_[i];
    if (moving) {
      const bool locked = ws.wheel_speed < 0.05 * s.v;
      if (locked) w.lock_time += s.dt;
      if (locked && ws.active) w.lock_time_active += s.dt;
      max_slip_ = any_slip_ ? std::max(max_slip_, ws.slip) : ws.slip;
      min_slip_ = any_slip_ ? std::min(min_slip_, ws.slip) : ws.slip;
      any_slip_ = true;
    }
    if (ws.active) {
      any_active = true;
      if (!w.was_active) w.active_since = s.t - s.dt;
      const double e = ws.slip - ws.slip_ref;
      err2_sum_ += e * e * s.dt;
      err_time_ += s.dt;
      if (s.t - w.active_since > settle_time_ + 1e-12) {
        band_total_ += s.dt;
        if (std::abs(e) <= slip_band_) band_time_ += s.dt;
      }
    }
    w.was_active = ws.active;
    if (stop_time_ && s.t >= *stop_time_ + rest_settle_) {
      w.rest_max_speed = std::max(w.rest_max_speed, std::abs(ws.wheel_speed));
      const int sg = ws.fx > kFxChatter ? 1 : (ws.fx < -kFxChatter ? -1 : 0);
      if (sg != 0) {
        if (w.last_fx_sign != 0 && sg != w.last_fx_sign) ++w.fx_sign_changes;
        w.last_fx_sign = sg;
      }
    }
  }
  if (any_active) active_time_ += s.dt;
  if (s.has_v_ref) {
    has_v_ref_ = true;
    if (s.v_forward > kVrefMinSpeed) {
      const double e = s.v_ref - s.v_forward;
      const double rel = std::abs(e) / s.v_forward;
      vref_max_rel_ = std::max(vref_max_rel_, rel);
      vref_max_abs_ = std::max(vref_max_abs_, std::abs(e));
      vref_err2_ += rel * rel * s.dt;
      vref_time_ += s.dt;
    }
  }
  for (const WheelSample& ws : s.wheels) max_drift_ = std::max(max_drift_, ws.joint_drift);
  if (stop_time_ && s.t >= *stop_time_ + rest_settle_) {
    // Creep is the car moving over the road: each hub's horizontal displacement from where
    // it was at the start of the window. Not the body's centre of mass: after a braked stop
    // the car's body pitches back on its springs (the dive releasing) and its centre of mass
    // moves back by about its height over the pitch centre times the pitch change
    // (docs/metrics.md, "Rest"), while the wheels stay where they are.
    if (!rest_seen_) {
      rest_hub0_.resize(s.wheels.size());
      for (std::size_t i = 0; i < s.wheels.size(); ++i) rest_hub0_[i] = {s.wheels[i].hub_x, s.wheels[i].hub_y};
    }
    rest_seen_ = true;
    rest_max_speed_ = std::max(rest_max_speed_, std::abs(s.v));
    for (std::size_t i = 0; i < s.wheels.size() && i < rest_hub0_.size(); ++i)
      rest_creep_ = std::max(rest_creep_, std::hypot(s.wheels[i].hub_x - rest_hub0_[i][0],
                                                     s.wheels[i].hub_y - rest_hub0_[i][1]));
  }
  prev_v_ = s.v;
  prev_x_ = s.x;
  prev_t_ = s.t;
  prev_y_ = s.y;
  prev_yaw_ = s.yaw;
  have_prev_ = true;
}

MetricValues MetricAccumulator::values() const {
  MetricValues m;
  for (const auto& n : metric_names()) m[n] = std::nullopt;
  if (braking_started_ && stop_time_) {
    m["stopping_distance_m"] = *stop_x_ - brake_x0_;
    m["stopping_time_s"] = *stop_time_ - brake_t0_;
  }
  if (braking_started_) {
    const double t_end = stop_time_ ? *stop_time_ : final_t_;
    const double v_end = stop_time_ ? *stop_v_ : final_v_;
    if (t_end > brake_t0_) m["mean_decel_mps2"] = (brake_v0_ - v_end) / (t_end - brake_t0_);
    if (x80_ && x10_ && *x10_ > *x80_) {
      const double vb = 0.8 * brake_v0_, ve = 0.1 * brake_v0_;
      m["mfdd_mps2"] = (vb * vb - ve * ve) / (2.0 * (*x10_ - *x80_));
    }
    if (t45_ && t15_ && *t15_ > *t45_) m["z_al"] = 0.849 / (*t15_ - *t45_);
    m["peak_decel_mps2"] = peak_decel_;
    m["heading_change_rad"] = max_heading_change_;
    m["lateral_deviation_m"] = max_lateral_dev_;
    m["final_heading_rad"] = final_yaw_ - brake_yaw0_;
    m["final_lateral_m"] = final_y_ - brake_y0_;
  }
  double lock = 0.0, lock_active = 0.0, rest_w = 0.0;
  int changes = 0;
  for (std::size_t i = 0; i < w_.size(); ++i) {
    lock = std::max(lock, w_[i].lock_time);
    lock_active = std::max(lock_active, w_[i].lock_time_active);
    rest_w = std::max(rest_w, w_[i].rest_max_speed);
    changes = std::max(changes, w_[i].fx_sign_changes);
    if (i < kMaxWheels) m["w" + std::to_string(i) + "_lock_time_s"] = w_[i].lock_time;
  }
  m["wheel_lock_time_s"] = lock;
  m["lock_time_active_s"] = lock_active;
  m["controller_active_time_s"] = active_time_;
  m["peak_yaw_rate_radps"] = peak_yaw_rate_;
  m["max_joint_drift_m"] = max_drift_;
  if (has_path_) m["path_deviation_m"] = path_dev_;
  if (win_v0_ && win_v1_ && *win_to_ > *win_from_) m["window_decel_mps2"] = (*win_v0_ - *win_v1_) / (*win_to_ - *win_from_);
  if (err_time_ > 0.0) m["slip_rms_error"] = std::sqrt(err2_sum_ / err_time_);
  if (band_total_ > 0.0) m["slip_band_fraction"] = band_time_ / band_total_;
  if (any_slip_) {
    m["max_slip"] = max_slip_;
    m["min_slip"] = min_slip_;
  }
  m["final_speed_mps"] = final_v_;
  m["final_time_s"] = final_t_;
  m["final_distance_m"] = final_x_;
  m["mu_est_final"] = mu_est_;
  if (rest_seen_) {
    m["rest_max_speed_mps"] = rest_max_speed_;
    m["rest_max_wheel_speed_mps"] = rest_w;
    m["rest_creep_m"] = rest_creep_;
  }
  if (rest_seen_) m["rest_fx_sign_changes"] = changes;
  if (has_v_ref_ && vref_time_ > 0.0) {
    m["vref_max_error"] = vref_max_rel_;
    m["vref_rms_error"] = std::sqrt(vref_err2_ / vref_time_);
    m["vref_max_error_mps"] = vref_max_abs_;
  }
  return m;
}

}  // namespace tl
