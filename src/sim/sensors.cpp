#include "tractionlab/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tl {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

long whole_steps(double period, double dt) { return std::max(0L, std::lround(period / dt)); }

// Random streams: one per wheel ring, one per inertial channel.
constexpr std::uint64_t kStreamAx = 16, kStreamAy = 17, kStreamYaw = 18;

}  // namespace

Rng::Rng(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = uniform(), u2 = uniform();
  const double rad = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_ = rad * std::sin(a);
  has_spare_ = true;
  return rad * std::cos(a);
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t x = seed * 0x100000001B3ULL + stream;
  splitmix64(x);
  return splitmix64(x);
}

// ---------------------------------------------------------------- wheel ring

ToothedRing::ToothedRing(const WheelSensorSpec& spec, double radius, double dt, std::uint64_t seed)
    : spec_(spec), pitch_(2.0 * std::numbers::pi / spec.teeth), radius_(radius), dt_(dt), rng_(seed) {
  window_steps_ = std::max(1L, whole_steps(spec.window, dt));
  filter_gain_ = spec.filter > 0.0 ? 1.0 - std::exp(-dt / spec.filter) : 1.0;
  delay_steps_ = whole_steps(spec.delay, dt);
}

double ToothedRing::reading(double omega_m) {
  const double v = omega_m * radius_;
  if (v < spec_.min_speed) return 0.0;  // dropout: no signal
  return spec_.noise > 0.0 ? std::max(0.0, v + spec_.noise * rng_.normal()) : v;
}

void ToothedRing::start(double t0, double angle, double omega0) {
  t_prev_ = t0;
  angle_prev_ = angle;
  index_ = static_cast<long>(std::floor(angle / pitch_));
  const double w = std::abs(omega0);
  // The ring has turned at omega0 before t0: its last edge and period are known.
  if (w * radius_ > 0.0) {
    const double since = (angle - static_cast<double>(index_) * pitch_) / std::max(w, 1e-300);
    period_ = pitch_ / w;
    t_edge_ = t0 - (omega0 >= 0.0 ? since : period_ - since);
    have_edge_ = true;
  }
  raw_ = reading(w);
  filtered_ = raw_;
  out_ = raw_;
  mid_ = t0;
  out_mid_ = t0;
  line_.reset(delay_steps_, raw_);
  mid_line_.reset(delay_steps_, t0);
}

void ToothedRing::sample(double t, double angle) {
  const long index = static_cast<long>(std::floor(angle / pitch_));
  const long n = std::labs(index - index_);
  if (spec_.method == WheelSensing::Period) {
    if (n > 0) {
      // The last edge crossed in this step, its time interpolated in the step.
      const double edge_angle = static_cast<double>(index > index_ ? index : index + 1) * pitch_;
      double te = t_prev_ + (edge_angle - angle_prev_) / (angle - angle_prev_) * (t - t_prev_);
      if (spec_.timer > 0.0) te = std::floor(te / spec_.timer) * spec_.timer;  // the timer's tick before the edge
      if (have_edge_ && te > t_edge_) {
        period_ = (te - t_edge_) / static_cast<double>(n);
        raw_ = reading(pitch_ / period_);
        mid_ = 0.5 * (te + t_edge_);  // the mean speed over the interval: the speed at its middle
      }
      t_edge_ = te;
      have_edge_ = true;
    } else if (have_edge_ && raw_ > 0.0 && t - t_edge_ > 2.0 * period_) {
      // An edge missing (none for twice the last period): the wheel has slowed; its mean
      // speed since the last edge is below pitch / (t - t_edge), and so is the reading.
      const double bound = pitch_ / (t - t_edge_) * radius_;
      if (bound < raw_) {
        raw_ = bound < spec_.min_speed ? 0.0 : bound;
        mid_ = 0.5 * (t_edge_ + t);
      }
    }
  } else {
    count_ += n;
    if (++steps_ >= window_steps_) {
      raw_ = reading(static_cast<double>(count_) * pitch_ / (static_cast<double>(steps_) * dt_));
      mid_ = t - 0.5 * static_cast<double>(steps_) * dt_;
      count_ = 0;
      steps_ = 0;
    }
  }
  if (filter_gain_ < 1.0) filtered_ += filter_gain_ * (raw_ - filtered_);
  else filtered_ = raw_;
  edges_ += n;
  index_ = index;
  t_prev_ = t;
  angle_prev_ = angle;
  // A first-order low-pass lags a ramp by its time constant.
  const double mid = mid_ - (filter_gain_ < 1.0 ? spec_.filter : 0.0);
  out_ = line_.push(filtered_);
  out_mid_ = mid_line_.push(mid);
}

// ---------------------------------------------------------------- inertial

InertialChannel::InertialChannel(const InertialChannelSpec& spec, double dt, std::uint64_t seed, double sign)
    : spec_(spec), delay_steps_(whole_steps(spec.delay, dt)), rng_(seed), sign_(sign) {}

void InertialChannel::sample(double truth) {
  if (!primed_) {
    line_.reset(delay_steps_, truth);
    primed_ = true;
  }
  out_ = line_.push(truth);
}

double InertialChannel::read() {
  double x = out_ + spec_.bias;
  if (spec_.noise > 0.0) x += sign_ * spec_.noise * rng_.normal();
  return x;
}

void specific_force(const std::array<double, 4>& q, double a_x, double a_y, double g, double& f_x, double& f_y) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  // World z components of the chassis x and y axes (rows of the rotation matrix).
  const double xz = 2.0 * (x * z - w * y);
  const double yz = 2.0 * (y * z + w * x);
  // f = a - g_vec with g_vec = (0, 0, -g): f . e = a . e + g (e . z).
  f_x = a_x + g * xz;
  f_y = a_y + g * yz;
}

// ---------------------------------------------------------------- estimator

double SpeedEstimatorState::update(const std::vector<double>& wheels, double ax, bool braking, bool traction, double dt) {
  return update(wheels, std::vector<double>(wheels.size(), 0.0), ax, braking, traction, braking || traction, dt);
}

double SpeedEstimatorState::update(const std::vector<double>& wheels, const std::vector<double>& ages, double ax,
                                   bool braking, bool traction, bool regulating, double dt) {
  if (spec_.type == SpeedEstimator::SelectHigh || !started_) {
    double hi = 0.0, lo = wheels.empty() ? 0.0 : wheels[0];
    for (double w : wheels) {
      hi = std::max(hi, w);
      lo = std::min(lo, w);
    }
    // In traction the driven wheels spin faster than the vehicle: the slowest wheel is the best bound.
    const double sel = traction && !braking ? lo : hi;
    if (!started_) {
      started_ = true;
      v_ = sel;
      b_ = 0.0;
      track_.assign(wheels.size(), Track{});
      return v_;
    }
    v_ = std::clamp(sel, v_ - spec_.decel_limit * dt, v_ + spec_.accel_limit * dt);
    return v_;
  }
  // Fusion: v' = a_s - b + corrections (docs/sensors.md). The braking pitch:
  // f_x = a - g sin(pitch) with pitch = -k a, so a = f_x / (1 + g k).
  // The body pitches with the brake forces at the ground: the deceleration less the
  // coasting share that does not pitch it (drag at the centre of mass, the rolling
  // resistance's share r / h at the axle): d = coast_rolling + coast_drag v^2.
  const bool coast = spec_.coast_rolling > 0.0 || spec_.coast_drag > 0.0;
  const double drag = coast ? spec_.coast_rolling + spec_.coast_drag * v_ * v_ : 0.0;
  double a;
  if (spec_.pitch_frequency > 0.0) {
    // The pitch with its dynamics: I theta'' + C theta' + K theta = -m h (a + d), i.e.
    // theta'' = wn^2 (-k (a + d) - theta) - 2 zeta wn theta' (static gain k = pitch_gradient),
    // driven by the estimated acceleration; f_x = a - g theta, so a = f_x + g theta.
    // pitch_tilt: the accelerometer's axis pitches with the body, f_x = A cos theta - g sin theta.
    a = spec_.pitch_tilt ? (ax + 9.81 * std::sin(pitch_)) / std::cos(pitch_) - b_ : ax + 9.81 * pitch_ - b_;
    const double wn = 2.0 * std::numbers::pi * spec_.pitch_frequency;
    // pitch_spring_share: the suspension line pitches with the body, so each spring also takes
    // the component H theta of the horizontal force through its joint (H = F_z A / g): the pitch
    // stiffens by the factor 1 + k_p share A (A / g + balance), A = -a (docs/sensors.md).
    const double stiff =
        spec_.pitch_spring_share > 0.0
            ? 1.0 + spec_.pitch_gradient * spec_.pitch_spring_share * -a * (-a / 9.81 + spec_.pitch_load_balance)
            : 1.0;
    pitch_rate_ += dt * (wn * wn * (-spec_.pitch_gradient * (a + drag) - stiff * pitch_) -
                         2.0 * spec_.pitch_damping * wn * pitch_rate_);
    pitch_ += dt * pitch_rate_;
  } else if (coast) {
    // Static: f_x = a + g k (a + d).
    a = (ax - 9.81 * spec_.pitch_gradient * drag) / (1.0 + 9.81 * spec_.pitch_gradient) - b_;
  } else {
    a = ax / (1.0 + 9.81 * spec_.pitch_gradient) - b_;
  }
  // roll_fit: leaving the roll, the offset and the speed come from the least-squares line
  // y = w - A = v0 - b t through the window (docs/sensors.md), if the window is full.
  const bool rolling = !braking && !traction;
  if (spec_.roll_fit > 0.0) {
    if (!rolling && rolled_) {
      const long n = fit_n_;
      if (n >= 2 && static_cast<std::size_t>(n) == fit_y_.size()) {
        const double nd = static_cast<double>(n), m = 0.5 * (nd - 1.0);
        const double beta = (fit_sky_ - m * fit_sy_) / (nd * (nd * nd - 1.0) / 12.0);  // m/s a tick
        // Undo this tick's prediction with the old offset, redo it with the fitted one.
        const double a_raw = a + b_;
        b_ = -beta / fit_dt_;
        a = a_raw - b_;
        v_ = fit_ref_ + fit_sy_ / nd + beta * m + fit_acc_;  // the line at the last rolling tick
      }
      fit_clear();
    }
    if (rolling) fit_acc_ += (a + b_) * dt;  // the accelerometer integrated without the offset
  }
  rolled_ = rolling;
  v_ += a * dt;
  // Each reading is the wheel's speed `age` ago: brought to now with the estimate's
  // acceleration (a wheel in stable slip decelerates with the car).
  double hi = 0.0, lo = 0.0;
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const double w = wheels[i] > 0.0 ? std::max(0.0, wheels[i] + a * ages[i]) : 0.0;
    hi = std::max(hi, w);
    lo = i == 0 ? w : std::min(lo, w);
    // Stable slip: the wheel's ratio to the estimate holds within stable_band of its
    // 0.1 s mean. Above the estimate: how long, and by at least how much.
    Track& k = track_[i];
    if (w <= 0.0 || v_ <= 0.0) {
      k = Track{};
      continue;
    }
    const double r = w / v_;
    k.ratio = k.ratio > 0.0 ? k.ratio + std::min(1.0, dt / 0.1) * (r - k.ratio) : r;
    k.stable = std::abs(r - k.ratio) < spec_.stable_band ? k.stable + dt : 0.0;
    const double e = w - v_;
    if (e > 0.0) {
      k.min_excess = k.above > 0.0 ? std::min(k.min_excess, e) : e;
      k.above += dt;
    } else {
      k.above = 0.0;
    }
  }
  if (!braking && !traction) {
    // Rolling freely (no brake, no law): the wheels roll with small slip; a second-order
    // observer (corner w0, damping 0.7) corrects v and the accelerometer's offset b both ways.
    anchor_ = -1;
    // The fastest wheel rolls with the slip of its rolling resistance: v = w / (1 - roll_slip).
    if (spec_.roll_slip > 0.0) hi /= 1.0 - spec_.roll_slip;
    if (spec_.roll_fit > 0.0) {
      const std::size_t size = static_cast<std::size_t>(std::max(2L, std::lround(spec_.roll_fit / dt)));
      if (fit_y_.size() != size) {
        fit_y_.assign(size, 0.0);  // once: the control period is fixed
        fit_clear();
      }
      fit_dt_ = dt;
      if (fit_n_ == 0) fit_ref_ = hi - fit_acc_;
      const double y = hi - fit_acc_ - fit_ref_;
      if (static_cast<std::size_t>(fit_n_) == size) {
        // Drop the oldest (position 0): every other position moves down by one.
        const double y_old = fit_y_[fit_head_];
        fit_sky_ -= fit_sy_ - y_old;
        fit_sy_ -= y_old;
        --fit_n_;
      }
      fit_y_[fit_head_] = y;
      fit_head_ = fit_head_ + 1 == size ? 0 : fit_head_ + 1;
      fit_sky_ += static_cast<double>(fit_n_) * y;
      fit_sy_ += y;
      ++fit_n_;
    }
    const double e = hi - v_;
    const double w0 = 2.0 * std::numbers::pi * spec_.bandwidth;
    v_ += std::min(1.0, 1.4 * w0 * dt) * e;
    b_ -= w0 * w0 * dt * e;
  } else if (traction && !braking) {
    // The driven wheels spin: only a wheel slower than the estimate corrects it (down).
    anchor_ = -1;
    const double e = lo - v_;
    if (e < 0.0) v_ -= std::min(std::min(1.0, dt / spec_.catch_up) * -e, spec_.rise_limit * dt);
  } else {
    // Braking. Steady braking (no law regulating): a wheel that has held a small slip
    // for anchor_time keeps its ratio w / v while the brake force holds (the slip is a
    // function of the force); the estimate follows w / r0 and learns the offset b from it.
    if (anchor_ >= 0 && (regulating || track_[static_cast<std::size_t>(anchor_)].stable <= 0.0)) anchor_ = -1;
    if (anchor_ < 0 && !regulating && spec_.anchor_slip > 0.0) {
      for (std::size_t i = 0; i < track_.size(); ++i) {
        const Track& k = track_[i];
        if (k.stable >= spec_.anchor_time - 0.5 * dt && 1.0 - k.ratio < spec_.anchor_slip &&
            (anchor_ < 0 || k.ratio > track_[static_cast<std::size_t>(anchor_)].ratio))
          anchor_ = static_cast<int>(i);
      }
      if (anchor_ >= 0) r0_ = track_[static_cast<std::size_t>(anchor_)].ratio;
    }
    if (anchor_ >= 0) {
      const std::size_t i = static_cast<std::size_t>(anchor_);
      const double w = std::max(0.0, wheels[i] + a * ages[i]);
      const double e = w / r0_ - v_;
      const double wa = 2.0 * std::numbers::pi * spec_.anchor_bandwidth;
      v_ += std::min(1.0, 1.4 * wa * dt) * e;
      b_ -= wa * wa * dt * e;
    }
    // A braked wheel is slower than the car: only a wheel that has read above the
    // estimate for `confirm` is information (a released wheel overshoots the ground
    // speed briefly on the tire's compliance). It raises the estimate by its smallest
    // excess in that time, with time constant catch_up, at most rise_limit.
    // The overshoot relaxes over a travel (the tire's relaxation length), so at low speed it
    // lasts longer than `confirm`: the wait is also confirm_travel at the estimated speed.
    const double confirm =
        spec_.confirm_travel > 0.0 ? std::max(spec_.confirm, spec_.confirm_travel / std::max(v_, 0.1)) : spec_.confirm;
    double excess = 0.0;
    for (const Track& k : track_)
      if (k.above > 0.0 && k.above >= confirm - 0.5 * dt) excess = std::max(excess, k.min_excess);
    if (excess > 0.0) v_ += std::min(std::min(1.0, dt / spec_.catch_up) * excess, spec_.rise_limit * dt);
  }
  v_ = std::max(0.0, v_);
  return v_;
}

void SpeedEstimatorState::fit_clear() {
  fit_head_ = 0;
  fit_n_ = 0;
  fit_acc_ = 0.0;
  fit_ref_ = 0.0;
  fit_sy_ = 0.0;
  fit_sky_ = 0.0;
}

// ---------------------------------------------------------------- chain

SensorChain::SensorChain(const SensorSpec& spec, const PlantState& s0, double wheel_radius, double dt, bool car)
    : car_(car),
      ax_ch_(spec.accel, dt, stream_seed(static_cast<std::uint64_t>(spec.seed), kStreamAx), 1.0),
      ay_ch_(spec.lateral, dt, stream_seed(static_cast<std::uint64_t>(spec.seed), kStreamAy), spec.mirror ? -1.0 : 1.0),
      yaw_ch_(spec.yaw_rate, dt, stream_seed(static_cast<std::uint64_t>(spec.seed), kStreamYaw), spec.mirror ? -1.0 : 1.0),
      est_(spec.estimator) {
  const double r_ecu = wheel_radius * (1.0 + spec.wheel.radius_error);
  for (std::size_t i = 0; i < s0.wheels.size(); ++i) {
    // Mirror: the left wheel draws its right twin's stream (0 <-> 1, 2 <-> 3).
    const std::uint64_t stream = spec.mirror && car ? (i ^ 1U) : i;
    rings_.emplace_back(spec.wheel, r_ecu, dt, stream_seed(static_cast<std::uint64_t>(spec.seed), stream));
    rings_.back().start(s0.t, s0.wheels[i].spin_angle, s0.wheels[i].omega);
  }
  wheel_speed_.resize(rings_.size());
  wheel_age_.assign(rings_.size(), 0.0);
  for (std::size_t i = 0; i < rings_.size(); ++i) wheel_speed_[i] = rings_[i].speed();
  sample_inertial(s0);
  est_.update(wheel_speed_, 0.0, false, false, 0.0);  // the estimate at t = 0: the wheels (rolling freely)
}

void SensorChain::sample_inertial(const PlantState& s) {
  if (car_) {
    double fx = 0.0, fy = 0.0;
    specific_force(s.orientation, s.ax, s.ay, kGravity, fx, fy);
    ax_ch_.sample(fx);
    ay_ch_.sample(fy);
    yaw_ch_.sample(s.yaw_rate);
  } else {
    ax_ch_.sample(s.a);  // the quarter car's body does not pitch, its road is level
  }
}

void SensorChain::sample(const PlantState& s) {
  for (std::size_t i = 0; i < rings_.size(); ++i) {
    rings_[i].sample(s.t, s.wheels[i].spin_angle);
    wheel_speed_[i] = rings_[i].speed();
    wheel_age_[i] = rings_[i].age();
  }
  sample_inertial(s);
}

void SensorChain::control_tick(bool braking, bool traction, double dt_control, bool regulating) {
  ax_ = ax_ch_.read();
  if (car_) {
    ay_ = ay_ch_.read();
    yaw_rate_ = yaw_ch_.read();
  }
  est_.update(wheel_speed_, wheel_age_, ax_, braking, traction, regulating, dt_control);
}

}  // namespace tl
