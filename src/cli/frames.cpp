#include "frames.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "tractionlab/render/frame_sink.hpp"

namespace tl::cli {
namespace {

// A frames folder holds one run's frames: an earlier run's frame_NNNNNN.png (and
// their .part files) are removed before the first frame, so a shorter run leaves
// none of a longer one's (README "Files appear only when complete").
void remove_earlier_frames(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    std::size_t i = 6;
    if (n.rfind("frame_", 0) != 0) continue;
    while (i < n.size() && std::isdigit(static_cast<unsigned char>(n[i]))) ++i;
    const std::string rest = n.substr(i);
    if (i > 6 && (rest == ".png" || rest.rfind(".png.part", 0) == 0)) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

render::VehicleSnapshot snapshot(const Simulation& sim, const std::string& label) {
  const Scenario& sc = sim.scenario();
  const PlantState& s = sim.state();
  render::VehicleSnapshot v;
  v.label = label;
  v.t = s.t;
  const bool car = sc.car();
  v.chassis_position = {s.x, s.y, car ? s.z : s.z};
  v.chassis_orientation = s.orientation;
  if (car) v.chassis_size = {sc.vehicle.car.body_length, sc.vehicle.car.body_width, sc.vehicle.car.body_height};
  v.speed = s.v;
  for (std::size_t i = 0; i < s.wheels.size(); ++i) {
    const WheelState& w = s.wheels[i];
    const ctrl::WheelCommand& c = sim.command(i);
    render::WheelSnapshot ws;
    ws.position = w.position;
    ws.orientation = w.orientation;
    ws.spin_angle = w.spin_angle;
    ws.radius = sc.vehicle.wheel_radius;
    ws.width = sc.vehicle.wheel_width;
    ws.slip = w.slip;
    ws.slip_ref = c.slip_ref;
    ws.mu = w.mu;
    ws.mu_est = c.mu_est;
    ws.brake_torque = std::abs(w.brake_torque);
    ws.drive_torque = c.drive_torque;
    ws.fz = w.fz;
    ws.fx = w.fx;
    ws.fy = w.fy;
    ws.omega = w.omega;
    ws.slip_angle = w.slip_angle;
    if (i < sim.demand().wheels.size()) ws.brake_demand = sim.demand().wheels[i].brake;
    ws.abs_active = c.phase == ctrl::Phase::Braking;
    ws.tcs_active = c.phase == ctrl::Phase::Traction;
    v.wheels.push_back(ws);
  }
  return v;
}

render::RoadDescription road_of(const Scenario& sc) {
  render::RoadDescription rd;
  const double v_max = std::max(sc.initial_speed, 10.0);
  rd.x_begin = -20.0;
  rd.x_end = std::min(5000.0, v_max * sc.sim.duration * 1.2 + 60.0);
  rd.mu = sc.road.mu_time(0.0);
  // A circle leaves the 7 m road: draw a pad that holds it (centred on y = 0, the circle reaches 2 R).
  if (sc.car() && sc.driver.steering_mode == SteeringMode::Circle) rd.width = std::max(rd.width, 4.0 * sc.driver.circle_radius + 20.0);
  rd.mu_varies_in_time = !sc.road.mu_time.is_constant();
  for (const auto& p : sc.road.mu_time.points) rd.mu_levels.push_back(p.second);
  if (sc.road.has_zones) {
    const auto& pts = sc.road.mu_zones.points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      render::FrictionZone z;
      z.x_begin = i == 0 ? rd.x_begin : pts[i].first;
      z.x_end = i + 1 < pts.size() ? pts[i + 1].first : rd.x_end;
      z.mu = pts[i].second;
      rd.zones.push_back(z);
    }
    rd.mu_varies_in_time = false;
  }
  for (const FrictionArea& a : sc.road.areas) {
    const double x0 = std::max(a.x0, rd.x_begin), x1 = std::min(a.x1, rd.x_end);
    if (!(x1 > x0)) continue;
    auto zone = [&](double xa, double xb, double ya, double yb, double mu) {
      render::FrictionZone z;
      z.x_begin = xa;
      z.x_end = xb;
      z.y_min = ya;
      z.y_max = yb;
      z.mu = mu;
      rd.zones.push_back(z);
    };
    switch (a.kind) {
      case FrictionArea::Kind::Rectangle:
        zone(x0, x1, a.y0, a.y1, a.mu);
        break;
      case FrictionArea::Kind::Split:
        zone(x0, x1, a.y_split, 1e9, a.mu);
        zone(x0, x1, -1e9, a.y_split, a.mu_b);
        break;
      case FrictionArea::Kind::Checkerboard: {
        const double y0 = std::max(a.y0, -rd.width / 2), y1 = std::min(a.y1, rd.width / 2);
        int n = 0;
        for (double x = x0; x < x1 && n < 4000; x += a.size)
          for (double y = y0; y < y1 && n < 4000; y += a.size, ++n) {
            const long i = std::lround(std::floor((x - a.x0) / a.size)), j = std::lround(std::floor((y - a.y0) / a.size));
            zone(x, std::min(x + a.size, x1), y, std::min(y + a.size, y1), ((i + j) % 2 == 0) ? a.mu : a.mu_b);
          }
        break;
      }
    }
  }
  return rd;
}

}  // namespace

struct FrameRecorder::Impl {
  std::vector<std::unique_ptr<render::FrameSink>> sinks;
  std::vector<std::string> labels;
  render::Frame frame;
};

FrameRecorder::FrameRecorder(const FrameRequest& req, const Scenario& sc, const std::vector<std::string>& labels)
    : impl_(std::make_unique<Impl>()) {
  render::RenderOptions o;
  o.width = sc.render.width;
  o.height = sc.render.height;
  o.fps = sc.render.fps;
  o.camera = sc.render.camera;
  o.hud = sc.render.hud;
  o.forces = sc.render.forces;
  o.skid_slip_threshold = sc.render.skid_threshold;
  o.layout = sc.render.layout;
  o.progress = req.progress;
  fps_ = o.fps;
  total_ = static_cast<int>(std::floor(sc.sim.duration * fps_ + 1e-9)) + 1;
  o.expected_frames = total_;
  const render::RoadDescription road = road_of(sc);
  if (!req.frames_dir.empty()) {
    remove_earlier_frames(req.frames_dir);
    impl_->sinks.push_back(render::make_png_sink(req.frames_dir, o, road));
  }
  if (!req.video.empty()) impl_->sinks.push_back(render::make_video_sink(req.video, o, road));
  impl_->labels = labels;
}

FrameRecorder::~FrameRecorder() = default;

void FrameRecorder::observe(const std::vector<const Simulation*>& sims) {
  double t = 1e300;
  for (const Simulation* s : sims) t = std::min(t, s->done() ? 1e300 : s->t());
  if (t == 1e300) t = sims.front()->t();
  const double dt = sims.front()->scenario().sim.dt;
  while (next_ < total_ && t + 0.5 * dt >= next_ / fps_) {
    render::Frame& f = impl_->frame;
    f.t = next_ / fps_;
    f.views.clear();
    for (std::size_t i = 0; i < sims.size(); ++i) f.views.push_back(snapshot(*sims[i], impl_->labels[i]));
    for (auto& sink : impl_->sinks) sink->push(f);
    ++next_;
  }
}

void FrameRecorder::finish(const std::vector<const Simulation*>& sims) {
  // The runs have ended (or stopped early): hold their last state to the end.
  while (next_ < total_) {
    render::Frame& f = impl_->frame;
    f.t = next_ / fps_;
    f.views.clear();
    for (std::size_t i = 0; i < sims.size(); ++i) f.views.push_back(snapshot(*sims[i], impl_->labels[i]));
    for (auto& sink : impl_->sinks) sink->push(f);
    ++next_;
  }
  for (auto& sink : impl_->sinks) sink->finish();
}

}  // namespace tl::cli

extern "C" tl::cli::FrameRecorderApi* tractionlab_make_frame_recorder(const tl::cli::FrameRequest* req,
                                                                      const tl::Scenario* sc,
                                                                      const std::vector<std::string>* labels) {
  return new tl::cli::FrameRecorder(*req, *sc, *labels);
}

extern "C" const char* tractionlab_frames_abi() {
  static const std::string abi = tl::cli::frames_abi();
  return abi.c_str();
}
