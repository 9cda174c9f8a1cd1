// Frames per second of the render sinks on a synthetic braking run (no simulation):
// a 4-wheel car (or with --quarter a quarter car) from 100 km/h, one view ("ABS on", slip held near 0.12) or two
// views ("ABS off" locks its wheels and leaves skid marks).
//
//   render_bench [--frames N] [--width W] [--height H] [--camera C] [--compare] [--ghost]
//                [--sink png|mp4|none] [--out PATH] [--no-hud] [--quarter] [--forces] [--progress]
//
// Prints "<sink> WxH camera views: N frames in S s = R frames/s". `none` renders
// only (Renderer::render in this thread, no encoding).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>

#include "tractionlab/render/frame_sink.hpp"
#include "tractionlab/render/renderer.hpp"

using namespace tl::render;

namespace {

// CPU seconds used by this process and its waited-for children (ffmpeg): on a
// shared 2-core machine this is steadier than wall time.
double cpu_seconds() {
  double t = 0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    t += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return t;
}

RoadDescription bench_road() {
  RoadDescription r;
  r.x_begin = -20;
  r.x_end = 160;
  r.mu = 1.0;
  r.zones = {{25, 40, 0.55}, {40, 55, 0.1}, {55, 70, 0.3}};
  return r;
}

struct CarState {
  double x = 0, v = 100 / 3.6, spin = 0, omega = 0;
};

bool g_quarter = false;

VehicleSnapshot car(const std::string& label, const CarState& c, double t, bool locked, const RoadDescription& road) {
  VehicleSnapshot s;
  s.label = label;
  s.t = t;
  s.chassis_size = g_quarter ? std::array<double, 3>{0.8, 0.5, 0.35} : std::array<double, 3>{4.4, 1.8, 1.4};
  s.chassis_position = {c.x, 0, g_quarter ? 0.9 : 0.95};
  s.speed = c.v;
  const double r = 0.31;
  const std::array<std::array<double, 2>, 4> at = {{{1.35, 0.78}, {1.35, -0.78}, {-1.35, 0.78}, {-1.35, -0.78}}};
  for (int i = 0; i < (g_quarter ? 1 : 4); ++i) {
    WheelSnapshot w;
    w.position = g_quarter ? std::array<double, 3>{c.x, 0, r}
                           : std::array<double, 3>{c.x + at[static_cast<std::size_t>(i)][0], at[static_cast<std::size_t>(i)][1], r};
    w.radius = r;
    w.width = 0.22;
    w.spin_angle = c.spin;
    w.omega = c.omega;
    w.fz = g_quarter ? 4000 : 3700;
    w.fx = -w.fz * (locked ? 0.8 : 0.95);
    w.fy = w.fz * 0.05 * std::sin(3 * t + i);
    w.brake_demand = t > 0.2 ? 1500 : 0;
    w.slip = c.v < 0.05 ? 0.0 : locked ? 1.0 : 0.12 + 0.05 * std::sin(40 * t + i);
    w.slip_ref = locked ? 0.0 : 0.12;
    double mu = road.mu;
    for (const auto& z : road.zones)
      if (w.position[0] >= z.x_begin && w.position[0] < z.x_end) mu = z.mu;
    w.mu = mu;
    w.mu_est = locked ? 0.0 : mu * 0.95;
    w.brake_torque = c.v < 0.05 ? 0.0 : locked ? 3000 : 1400;
    w.abs_active = !locked && c.v > 0.05;
    s.wheels.push_back(w);
  }
  return s;
}

void advance(CarState& c, double dt, double decel, bool locked) {
  c.v = std::max(0.0, c.v - decel * dt);
  c.x += c.v * dt;
  c.omega = locked ? 0.0 : c.v * 0.88 / 0.31;
  c.spin += c.omega * dt;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  RenderOptions opt;
  opt.progress = false;
  std::string sink = "png", out;
  bool compare = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value after %s\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") frames = std::atoi(next().c_str());
    else if (a == "--width") opt.width = std::atoi(next().c_str());
    else if (a == "--height") opt.height = std::atoi(next().c_str());
    else if (a == "--camera") opt.camera = next();
    else if (a == "--sink") sink = next();
    else if (a == "--out") out = next();
    else if (a == "--compare") compare = true;
    else if (a == "--no-hud") opt.hud = false;
    else if (a == "--quarter") g_quarter = true;
    else if (a == "--forces") opt.forces = true;
    else if (a == "--ghost") opt.layout = "ghost";
    else if (a == "--progress") opt.progress = true;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (out.empty()) out = sink == "mp4" ? "/tmp/render_bench.mp4" : "/tmp/render_bench_frames";
  const RoadDescription road = bench_road();
  try {
    std::unique_ptr<FrameSink> s;
    std::unique_ptr<Renderer> r;
    Image img;
    opt.expected_frames = frames;
    const auto t0 = std::chrono::steady_clock::now();
    if (sink == "png") s = make_png_sink(out, opt, road);
    else if (sink == "mp4") s = make_video_sink(out, opt, road);
    else r = std::make_unique<Renderer>(opt, road);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = cpu_seconds();
    CarState on, off;
    const double dt = 1.0 / opt.fps;
    for (int k = 0; k < frames; ++k) {
      const double t = k * dt;
      Frame f;
      f.t = t;
      if (!std::getenv("RB_EMPTY")) f.views.push_back(car("ABS on", on, t, false, road));
      if (compare) f.views.push_back(car("ABS off", off, t, t > 0.2, road));
      if (s) s->push(f);
      else r->render(f, img);
      advance(on, dt, 8.5, false);
      advance(off, dt, t > 0.2 ? 6.8 : 8.5, t > 0.2);
    }
    if (s) s->finish();
    const auto t2 = std::chrono::steady_clock::now();
    const double secs = std::chrono::duration<double>(t2 - t1).count();
    const double cpu = cpu_seconds() - c1;
    std::printf("%s %dx%d %s %d run(s) %s: %d frames in %.2f s = %.1f frames/s, cpu %.2f ms/frame (sink set-up %.0f ms)\n",
                sink.c_str(), opt.width, opt.height, opt.camera.c_str(), compare ? 2 : 1, opt.layout.c_str(), frames, secs, frames / secs,
                1000 * cpu / frames, 1000 * std::chrono::duration<double>(t1 - t0).count());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
