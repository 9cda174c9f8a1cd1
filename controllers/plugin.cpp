#include "tractionlab/controllers/plugin.hpp"

#include <dlfcn.h>

#include <cstdint>
#include <cstring>
#include <filesystem>

namespace tl::ctrl {
namespace {

// The C codes are the C++ enumerators' values (update() converts by value).
static_assert(static_cast<int>(Phase::Inactive) == TL_PHASE_INACTIVE && static_cast<int>(Phase::Braking) == TL_PHASE_BRAKING &&
              static_cast<int>(Phase::Traction) == TL_PHASE_TRACTION);
static_assert(static_cast<int>(Valve::Torque) == TL_VALVE_TORQUE && static_cast<int>(Valve::Build) == TL_VALVE_BUILD &&
              static_cast<int>(Valve::Hold) == TL_VALVE_HOLD && static_cast<int>(Valve::Dump) == TL_VALVE_DUMP);

bool valid_name(const char* s, std::size_t cap) {
  const std::size_t n = ::strnlen(s, cap);
  if (n == 0 || n == cap) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = s[i];
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

}  // namespace

std::shared_ptr<const PluginLibrary> PluginLibrary::open(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw PluginError("the plugin library " + path + " does not exist or is not a file (expected a shared library, .so)");
  // RTLD_LOCAL: two plugins may use the same symbol names; RTLD_NOW: a missing
  // symbol of the plugin's own is found here, not in the middle of a run.
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = ::dlerror();
    throw PluginError("cannot load the plugin library " + path + ": " + (why ? why : "unknown error") +
                      " (expected a shared library built for this machine)");
  }
  ::dlerror();
  auto entry = reinterpret_cast<tl_controller_plugin_fn>(::dlsym(h, TL_PLUGIN_ENTRY_SYMBOL));
  if (!entry)
    throw PluginError("the plugin library " + path + " has no function " TL_PLUGIN_ENTRY_SYMBOL
                      " (expected `TL_PLUGIN_EXPORT const tl_plugin_api* " TL_PLUGIN_ENTRY_SYMBOL
                      "(uint32_t)`, tractionlab/controller_plugin.h)");
  const tl_plugin_api* api = entry(TL_PLUGIN_ABI_VERSION);
  const std::string want = std::to_string(TL_PLUGIN_ABI_VERSION);
  if (!api)
    throw PluginError("the plugin library " + path + " does not serve plugin ABI version " + want +
                      " (its " TL_PLUGIN_ENTRY_SYMBOL "(" + want + ") returned NULL)");
  if (api->abi_version != TL_PLUGIN_ABI_VERSION)
    throw PluginError("the plugin library " + path + " was built for plugin ABI version " +
                      std::to_string(api->abi_version) + " (expected " + want +
                      ": rebuild it against this tractionlab's controller_plugin.h)");
  if (api->struct_size < sizeof(tl_plugin_api))
    throw PluginError("the plugin library " + path + "'s function table is " + std::to_string(api->struct_size) +
                      " bytes (expected at least " + std::to_string(sizeof(tl_plugin_api)) +
                      ": rebuild it against this tractionlab's controller_plugin.h)");
  if (!api->create || !api->reset || !api->step || !api->destroy)
    throw PluginError("the plugin library " + path + "'s function table lacks " +
                      (!api->create ? "create" : !api->reset ? "reset" : !api->step ? "step" : "destroy") +
                      " (expected all of create, reset, step, destroy)");
  return std::make_shared<const PluginLibrary>(path, api);
}

std::string PluginLibrary::name() const {
  if (api_->name && *api_->name) return std::string(api_->name, ::strnlen(api_->name, 64));
  return std::filesystem::path(path_).filename().string();
}

PluginController::PluginController(std::shared_ptr<const PluginLibrary> lib, const PluginSetup& s) : lib_(std::move(lib)) {
  std::vector<tl_plugin_param> params;
  params.reserve(s.params.size());
  for (const auto& [k, v] : s.params) params.push_back({k.c_str(), v.c_str()});
  tl_plugin_config cfg{};
  cfg.struct_size = sizeof cfg;
  cfg.abi_version = TL_PLUGIN_ABI_VERSION;
  cfg.wheel = s.wheel;
  cfg.wheel_count = s.wheel_count;
  cfg.control_period = s.control_period;
  cfg.max_brake_torque = s.max_brake_torque;
  cfg.wheel_radius = s.wheel_radius;
  cfg.wheel_inertia = s.wheel_inertia;
  cfg.params = params.empty() ? nullptr : params.data();
  cfg.param_count = static_cast<std::uint32_t>(params.size());
  tl_plugin_info info{};
  info.struct_size = sizeof info;
  char error[TL_PLUGIN_ERROR_SIZE] = {};
  const tl_plugin_api& api = lib_->api();
  inst_ = api.create(&cfg, &info, error, sizeof error);
  error[sizeof error - 1] = '\0';
  if (!inst_)
    throw PluginError("the plugin " + lib_->name() + " (" + lib_->path() + ") refused its parameters for wheel " +
                      std::to_string(s.wheel) + ": " + (*error ? error : "(no message)"));
  std::string bad;
  if (info.diagnostic_count > TL_PLUGIN_MAX_DIAGNOSTICS) {
    bad = std::to_string(info.diagnostic_count) + " diagnostics (expected at most " + std::to_string(TL_PLUGIN_MAX_DIAGNOSTICS) + ")";
  } else {
    for (std::uint32_t i = 0; i < info.diagnostic_count && bad.empty(); ++i) {
      const char* n = info.diagnostic_names[i];
      if (!valid_name(n, TL_PLUGIN_NAME_SIZE)) {
        bad = "diagnostic " + std::to_string(i) + " has the name '" + std::string(n, ::strnlen(n, TL_PLUGIN_NAME_SIZE)) +
              "' (expected 1 to 31 characters of a-z, 0-9, _)";
        break;
      }
      for (const auto& o : diag_names_)
        if (o == n) bad = "diagnostic name '" + o + "' is declared twice (expected unique names)";
      diag_names_.emplace_back(n);
    }
  }
  if (!bad.empty()) {
    api.destroy(inst_);
    inst_ = nullptr;
    throw PluginError("the plugin " + lib_->name() + " (" + lib_->path() + "): " + bad);
  }
  step_ = api.step;
  meas_.wheel = s.wheel;
  api.reset(inst_);  // create, then reset: the state every run starts from
}

PluginController::~PluginController() {
  if (inst_) lib_->api().destroy(inst_);
}

void PluginController::reset() {
  lib_->api().reset(inst_);
  for (double& d : cmd_.diagnostics) d = 0.0;
}

WheelCommand PluginController::update(const WheelMeasurement& m, double dt) {
  // Field by field (volatile: no two fields in one wide store), so that each of the
  // plugin's 8-byte loads is forwarded from one store of the same size.
  volatile tl_plugin_measurement& mm = meas_;
  mm.t = m.t;
  mm.dt = dt;
  mm.v = m.v;
  mm.wheel_speed = m.wheel_speed;
  mm.brake_demand = m.brake_demand;
  mm.drive_demand = m.drive_demand;
  mm.ax = m.ax;
  mm.ay = m.ay;
  mm.yaw_rate = m.yaw_rate;
  mm.brake_pressure = m.brake_pressure;
  mm.v_estimated = m.v_estimated ? 1 : 0;
  // The defaults: ABS off (the driver's torques), nothing regulated.
  volatile tl_plugin_command& cc = cmd_;
  cc.brake_torque = m.brake_demand;
  cc.drive_torque = m.drive_demand;
  cc.phase = TL_PHASE_INACTIVE;
  cc.valve = TL_VALVE_TORQUE;
  cc.slip_ref = 0.0;
  cc.mu_est = 0.0;
  cc.control = 0.0;
  step_(inst_, &meas_, &cmd_);
  // Read back field by field (volatile: no two fields in one wide load). The plugin
  // stored some fields and the defaults above the others; a 16-byte load that spans
  // two stores cannot be forwarded from the store buffer and stalls the core
  // (with the volatile stores above: 35 to 17 ns a call at best, docs/benchmarks.md).
  const volatile tl_plugin_command& c = cmd_;
  WheelCommand out;
  out.brake_torque = c.brake_torque;
  out.drive_torque = c.drive_torque;
  // An unknown phase or valve is read as the safe one (inactive, torque request).
  const std::int32_t phase = c.phase, valve = c.valve;
  out.phase = static_cast<std::uint32_t>(phase) <= TL_PHASE_TRACTION ? static_cast<Phase>(phase) : Phase::Inactive;
  out.valve = static_cast<std::uint32_t>(valve) <= TL_VALVE_DUMP ? static_cast<Valve>(valve) : Valve::Torque;
  out.slip_ref = c.slip_ref;
  out.mu_est = c.mu_est;
  out.control = c.control;
  return out;
}

}  // namespace tl::ctrl
