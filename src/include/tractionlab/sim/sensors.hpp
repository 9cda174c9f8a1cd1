// The ECU's view of the plant (scenario `sensors:`, docs/sensors.md): toothed-ring
// wheel-speed sensors (period or count), the body's accelerometers and yaw-rate gyro
// (noise, bias, delay; they see gravity through pitch, roll and grade), and the
// vehicle reference-speed estimator (select-high with slope limits, or a fusion
// with the accelerometer). Every random source is a seeded stream of its own:
// the same scenario gives the same bytes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/sensor_spec.hpp"

namespace tl {

/// A small portable generator (SplitMix64 seeding xoshiro256**) and Box-Muller
/// normals: the same numbers on every compiler and standard library.
class Rng {
 public:
  Rng() : Rng(0) {}
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  double uniform();  ///< in (0, 1)
  double normal();   ///< zero mean, unit variance

 private:
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// A fixed transport delay of whole steps: a ring allocated once.
class DelayLine {
 public:
  /// steps: the delay; the line starts full of `fill`.
  void reset(long steps, double fill) {
    buf_.assign(static_cast<std::size_t>(steps), fill);
    head_ = 0;
  }
  bool empty() const { return buf_.empty(); }
  /// Push this step's value, return the one pushed `steps` ago.
  double push(double x) {
    if (buf_.empty()) return x;
    const double out = buf_[head_];
    buf_[head_] = x;
    head_ = head_ + 1 == buf_.size() ? 0 : head_ + 1;
    return out;
  }

 private:
  std::vector<double> buf_;
  std::size_t head_ = 0;
};

/// The seed of stream `stream` of a run seeded `seed` (SplitMix64 of both).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

/// One toothed ring and its ECU input. Fed the wheel's unwrapped spin angle once a
/// physics step; edge times are interpolated linearly in the step.
class ToothedRing {
 public:
  /// radius: the ECU's tire radius (m); dt: the physics step (s).
  ToothedRing(const WheelSensorSpec& spec, double radius, double dt, std::uint64_t seed);
  /// The state at the start (t0, angle, spin rate): the ring has been turning at omega0.
  void start(double t0, double angle, double omega0);
  /// The angle at time t (the end of a physics step).
  void sample(double t, double angle);
  /// The latest reading (after the delay), m/s, >= 0.
  double speed() const { return out_; }
  /// How old the latest reading is at the last sample, s: a period reading is the
  /// mean speed over the last tooth interval(s), the speed at their midpoint; a count
  /// the mean over its window; plus the ECU filter's lag (its time constant) and the delay.
  double age() const { return t_prev_ - out_mid_; }
  /// The reading the ring gives now without its delay line (tests).
  double raw() const { return raw_; }
  /// Edges seen so far (tests).
  long edges() const { return edges_; }

 private:
  double reading(double omega_m);
  WheelSensorSpec spec_;
  double pitch_;      // rad between edges
  double radius_;     // m
  double dt_;
  long window_steps_ = 1, delay_steps_ = 0;
  Rng rng_;
  double t_prev_ = 0.0, angle_prev_ = 0.0;
  long index_ = 0;               // floor(angle / pitch)
  bool have_edge_ = false;
  double t_edge_ = 0.0;          // time of the last edge (on the timer), s
  double period_ = 0.0;          // last measured period, s
  long count_ = 0, steps_ = 0;   // count: edges and steps in the window
  long edges_ = 0;
  double raw_ = 0.0, filtered_ = 0.0, out_ = 0.0;
  double filter_gain_ = 1.0;     // the ECU's low-pass, per physics step
  DelayLine line_;               // delay line, one value a physics step
  double mid_ = 0.0, out_mid_ = 0.0;  // the time the raw / output reading stands for, s
  DelayLine mid_line_;           // delay line of mid_ - filter
};

/// One inertial channel: the true signal through a delay line, then bias and noise at each reading.
class InertialChannel {
 public:
  InertialChannel(const InertialChannelSpec& spec, double dt, std::uint64_t seed, double sign);
  void sample(double truth);
  /// The ECU's reading now (draws the noise).
  double read();

 private:
  InertialChannelSpec spec_;
  long delay_steps_ = 0;
  Rng rng_;
  double sign_;
  DelayLine line_;
  bool primed_ = false;
  double out_ = 0.0;
};

/// The reference-speed estimator (runs on control ticks).
class SpeedEstimatorState {
 public:
  explicit SpeedEstimatorState(const EstimatorSpec& spec) : spec_(spec) {}
  /// wheels: the sensed wheel speeds (m/s); ax: the sensed longitudinal acceleration (m/s^2);
  /// braking / traction: a law regulates some wheel in braking / traction now (the ECU's own state).
  double update(const std::vector<double>& wheels, double ax, bool braking, bool traction, double dt);
  /// The same with the readings' ages (s, ToothedRing::age) and whether a law regulates
  /// some wheel now (`regulating`; braking without it is the driver's steady braking).
  double update(const std::vector<double>& wheels, const std::vector<double>& ages, double ax, bool braking,
                bool traction, bool regulating, double dt);
  double value() const { return v_; }
  double bias() const { return b_; }
  /// The wheel the fusion anchors to in stable braking (-1: none), and its speed ratio w / v then.
  int anchor() const { return anchor_; }
  double anchor_ratio() const { return r0_; }
  /// The pitch model's pitch (pitch_frequency > 0), rad, nose down positive.
  double pitch() const { return pitch_; }
  /// The least-squares fit over the roll (roll_fit > 0): samples in its window now.
  long fit_samples() const { return fit_n_; }

 private:
  EstimatorSpec spec_;
  bool started_ = false;
  double v_ = 0.0, b_ = 0.0;
  struct Track {
    double ratio = 0.0;     // low-passed w / v_ref
    double stable = 0.0;    // how long its ratio has held within stable_band, s
    double above = 0.0;     // how long it has read above the estimate, s
    double min_excess = 0.0;  // its smallest excess over the estimate in that time, m/s
  };
  std::vector<Track> track_;
  int anchor_ = -1;
  double r0_ = 1.0;
  double pitch_ = 0.0, pitch_rate_ = 0.0;  // the pitch model's state (pitch_frequency > 0), rad, rad/s
  // roll_fit > 0: y_k = w_k - A_k (the fastest wheel less the accelerometer integrated
  // without the offset) against the tick, over a sliding window of ticks.
  void fit_clear();
  std::vector<double> fit_y_;   // ring of the window's y - y_ref, allocated once
  std::size_t fit_head_ = 0;
  long fit_n_ = 0;              // samples in the window
  double fit_acc_ = 0.0, fit_ref_ = 0.0;  // A (m/s), y_ref (m/s)
  double fit_sy_ = 0.0, fit_sky_ = 0.0;  // sum of y, of its position (0: the oldest) times y
  double fit_dt_ = 0.0;         // the control period the window was sized for, s
  bool rolled_ = false;         // the last tick was rolling freely
};

/// Specific force a body-fixed accelerometer reads, m/s^2: the body's acceleration
/// minus gravity, along the chassis x (forward) and y (left) axes. q: chassis
/// quaternion w, x, y, z (world z up); a_x, a_y: the body's kinematic acceleration
/// in the chassis frame.
void specific_force(const std::array<double, 4>& q, double a_x, double a_y, double g, double& f_x, double& f_y);

/// Everything the ECU senses, for one vehicle.
class SensorChain {
 public:
  SensorChain(const SensorSpec& spec, const PlantState& s0, double wheel_radius, double dt, bool car);
  /// Once a physics step, with the state at its end (t > previous).
  void sample(const PlantState& s);
  /// On a control tick: read the inertial sensors and run the estimator. braking: the
  /// brake switch or a law braking; regulating: a law regulates some wheel (in either direction).
  void control_tick(bool braking, bool traction, double dt_control, bool regulating = true);

  double wheel_speed(std::size_t i) const { return wheel_speed_[i]; }
  double v_ref() const { return est_.value(); }
  double ax() const { return ax_; }
  double ay() const { return ay_; }
  double yaw_rate() const { return yaw_rate_; }

 private:
  void sample_inertial(const PlantState& s);
  static constexpr double kGravity = 9.81;
  bool car_;
  std::vector<ToothedRing> rings_;
  InertialChannel ax_ch_, ay_ch_, yaw_ch_;
  SpeedEstimatorState est_;
  std::vector<double> wheel_speed_, wheel_age_;
  double ax_ = 0.0, ay_ = 0.0, yaw_rate_ = 0.0;
};

}  // namespace tl
