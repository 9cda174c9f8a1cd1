// A controller from a plugin library (software in the loop): the C ABI of
// tractionlab/controller_plugin.h behind the WheelController interface.
// docs/plugins.md. The library is loaded with dlopen() and stays loaded for the
// life of the process (an instance's functions must outlive every Simulation).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tractionlab/controller_plugin.h"
#include "tractionlab/controllers/controller.hpp"

namespace tl::ctrl {

/// A plugin that cannot be loaded or refuses its parameters; what() is the whole
/// message (the path, and the plugin's own words where it gave some), no location.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A loaded library and its checked function table.
class PluginLibrary {
 public:
  /// dlopen() `path` and check its entry point, ABI version and table (throws PluginError).
  static std::shared_ptr<const PluginLibrary> open(const std::string& path);
  const tl_plugin_api& api() const { return *api_; }
  const std::string& path() const { return path_; }
  /// The table's name, or the file name.
  std::string name() const;

  PluginLibrary(std::string path, const tl_plugin_api* api) : path_(std::move(path)), api_(api) {}

 private:
  std::string path_;
  const tl_plugin_api* api_;
};

/// What one instance is created with (tl_plugin_config in C++ terms).
struct PluginSetup {
  int wheel = 0;                 ///< 0 the quarter car; car 0 FL, 1 FR, 2 RL, 3 RR
  int wheel_count = 1;           ///< 1 quarter car, 4 car
  double control_period = 1e-3;  ///< s
  double max_brake_torque = 0.0; ///< N m
  double wheel_radius = 0.0;     ///< m
  double wheel_inertia = 0.0;    ///< kg m^2
  std::vector<std::pair<std::string, std::string>> params;  ///< key, value (as written), sorted by key
};

class PluginController final : public WheelController {
 public:
  /// Creates the plugin's instance (throws PluginError with the plugin's message if it refuses,
  /// or if its declared diagnostics are malformed).
  PluginController(std::shared_ptr<const PluginLibrary> lib, const PluginSetup& setup);
  ~PluginController() override;
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;
  void reset() override;
  WheelCommand update(const WheelMeasurement& m, double dt) override;

  /// The declared diagnostics' names, in order.
  const std::vector<std::string>& diagnostic_names() const { return diag_names_; }
  /// Their values after the last update() (diagnostic_names().size() of them).
  const double* diagnostics() const { return cmd_.diagnostics; }

 private:
  std::shared_ptr<const PluginLibrary> lib_;
  void* inst_ = nullptr;
  void (*step_)(void*, const tl_plugin_measurement*, tl_plugin_command*) = nullptr;
  tl_plugin_measurement meas_{};
  tl_plugin_command cmd_{};
  std::vector<std::string> diag_names_;
};

}  // namespace tl::ctrl
