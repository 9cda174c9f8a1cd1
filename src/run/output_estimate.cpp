#include "tractionlab/run/output_estimate.hpp"

#include <sys/statvfs.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace tl {

std::size_t csv_columns(const Scenario& sc) {
  constexpr std::size_t kWheel = 15, kCarWheel = 3, kCarBody = 9;  // kWheelColumns, kCarWheelColumns, y..roll
  const std::size_t n = sc.car() ? 4 : 1;
  // A plugin's diagnostics: one column each per wheel it runs on.
  auto diag_of = [](const ControllerSpec& cs) { return cs.type == ControllerType::Plugin ? cs.plugin_diagnostics : 0; };
  const std::size_t diag = sc.car() ? 2 * (diag_of(sc.controller) + diag_of(sc.controller_rear)) : diag_of(sc.controller);
  return 3 + n * kWheel + 1 + (sc.car() ? kCarBody + n * kCarWheel : 0) + diag;
}

double csv_rows(const Scenario& sc) {
  const double steps = std::round(sc.sim.duration / sc.sim.dt);
  const double every = sc.sim.output_rate ? std::max(1.0, std::round(1.0 / *sc.sim.output_rate / sc.sim.dt)) : 1.0;
  return 2.0 + std::floor(steps / every);
}

double run_output_bytes(const Scenario& sc, bool csv) {
  constexpr double kSummary = 2048.0;
  return kSummary + (csv ? csv_rows(sc) * static_cast<double>(csv_columns(sc)) * kCsvBytesPerField : 0.0);
}

double frame_bytes(const Scenario& sc) {
  const double frames = std::floor(sc.sim.duration * sc.render.fps) + 1.0;
  return frames * sc.render.width * sc.render.height * kPngBytesPerPixel;
}

double video_bytes(const Scenario& sc) {
  const double frames = std::floor(sc.sim.duration * sc.render.fps) + 1.0;
  return frames * sc.render.width * sc.render.height * kVideoBytesPerPixel;
}

std::optional<double> free_bytes(const std::string& path) {
  fs::path p = path.empty() ? fs::path(".") : fs::path(path);
  std::error_code ec;
  while (!fs::exists(p, ec)) {
    if (!p.has_relative_path() || p.parent_path() == p) return std::nullopt;
    p = p.parent_path();
    if (p.empty()) p = ".";
  }
  struct statvfs st {};
  if (::statvfs(p.c_str(), &st) != 0 || st.f_blocks == 0) return std::nullopt;  // no size: /proc and the like
  return static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
}

std::string human_bytes(double b) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (b >= 1000.0 && u < 6) {
    b /= 1000.0;
    ++u;
  }
  char s[32];
  std::snprintf(s, sizeof s, b >= 100 || u == 0 ? "%.0f %s" : b >= 10 ? "%.1f %s" : "%.2f %s", b, units[u]);
  return s;
}

}  // namespace tl
