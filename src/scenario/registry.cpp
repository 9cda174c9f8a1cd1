// The plants and the controllers: one row each. A row names it (as a scenario
// writes it), says what it is, and builds it. Adding a controller: its two files
// in controllers/, its describe() there, one row here.
#include "tractionlab/scenario/registry.hpp"

#include "../plant/plants.hpp"
#include "tractionlab/controllers/adaptive_smc.hpp"
#include "tractionlab/controllers/bang_bang.hpp"
#include "tractionlab/controllers/plugin.hpp"
#include "tractionlab/controllers/rule_based.hpp"

namespace tl {
namespace {

std::unique_ptr<Plant> make_reference(const Scenario& sc) { return std::make_unique<ReferenceQuarterCar>(sc); }
std::unique_ptr<Plant> make_bullet_plant(const Scenario& sc) { return sc.car() ? make_bullet_car(sc) : make_bullet_quarter_car(sc); }

std::unique_ptr<ctrl::WheelController> make_none(const Scenario& sc, const ControllerSpec&, int) {
  return std::make_unique<ctrl::Passthrough>(sc.vehicle.max_brake_torque);
}
std::unique_ptr<ctrl::WheelController> make_smc(const Scenario&, const ControllerSpec& cs, int) {
  return std::make_unique<ctrl::AdaptiveSmc>(cs.smc);
}
std::unique_ptr<ctrl::WheelController> make_bang_bang(const Scenario&, const ControllerSpec& cs, int) {
  return std::make_unique<ctrl::BangBang>(cs.bang_bang);
}
std::unique_ptr<ctrl::WheelController> make_rule_based(const Scenario&, const ControllerSpec& cs, int) {
  return std::make_unique<ctrl::RuleBasedAbs>(cs.rule_based);
}

std::unique_ptr<ctrl::WheelController> make_plugin(const Scenario& sc, const ControllerSpec& cs, int wheel) {
  if (!cs.plugin) throw std::logic_error("controller type plugin without a loaded library (load_plugins)");
  return std::make_unique<ctrl::PluginController>(cs.plugin, plugin_setup(sc, cs, wheel));
}

const PlantRow kPlants[] = {
    {"bullet", PlantKind::Bullet, "Bullet: the quarter car as one body in reduced coordinates (M in translation, I in spin); the car's four wheel bodies", kBothModels, &make_bullet_plant},
    {"bullet_hinge", PlantKind::BulletHinge, "Bullet: a chassis and a wheel body on a hinge (the quarter car's cross-check)", kQuarterCar, &make_bullet_hinge_quarter_car},
    {"reference", PlantKind::Reference, "the paper's eqs. (1)-(2) integrated directly, the same tire and controller code (old name: ode)", kQuarterCar, &make_reference},
};

const ControllerRow kControllers[] = {
    {"none", ControllerType::None, "no controller: the driver's torques pass through (ABS/TCS off)", &make_none},
    {"adaptive_smc", ControllerType::AdaptiveSmc, "the paper's adaptive sliding-mode law: braking eq. (15), traction eq. (17) (docs/controller.md)", &make_smc},
    {"bang_bang", ControllerType::BangBang, "slip relay with a hydraulic lag (the Simulink ABS example)", &make_bang_bang},
    {"rule_based", ControllerType::RuleBased, "wheel-deceleration ABS cycle (Bosch-style phases)", &make_rule_based},
    {"plugin", ControllerType::Plugin, "the user's controller from a shared library with the C ABI of controller_plugin.h (docs/plugins.md)", &make_plugin},
};

// The names as the loader and the docs see them; "ode" is accepted as the old name of reference.
const Named<PlantKind> kPlantNames[] = {{"bullet", PlantKind::Bullet, kPlants[0].meaning},
                                        {"bullet_hinge", PlantKind::BulletHinge, kPlants[1].meaning},
                                        {"reference", PlantKind::Reference, kPlants[2].meaning},
                                        {"ode", PlantKind::Reference, "the old name of reference"}};
const Named<ControllerType> kControllerNames[] = {{"none", ControllerType::None, kControllers[0].meaning},
                                                  {"adaptive_smc", ControllerType::AdaptiveSmc, kControllers[1].meaning},
                                                  {"bang_bang", ControllerType::BangBang, kControllers[2].meaning},
                                                  {"rule_based", ControllerType::RuleBased, kControllers[3].meaning},
                                                  {"plugin", ControllerType::Plugin, kControllers[4].meaning}};

}  // namespace

ctrl::PluginSetup plugin_setup(const Scenario& sc, const ControllerSpec& cs, int wheel) {
  ctrl::PluginSetup s;
  s.wheel = wheel;
  s.wheel_count = sc.car() ? 4 : 1;
  s.control_period = 1.0 / cs.rate;
  s.max_brake_torque = sc.vehicle.max_brake_torque;
  s.wheel_radius = sc.vehicle.wheel_radius;
  s.wheel_inertia = sc.vehicle.wheel_inertia;
  s.params.assign(cs.params.begin(), cs.params.end());
  return s;
}

std::span<const PlantRow> plants() { return kPlants; }
std::span<const ControllerRow> controllers() { return kControllers; }
std::span<const Named<PlantKind>> plant_names() { return kPlantNames; }
std::span<const Named<ControllerType>> controller_names() { return kControllerNames; }

const PlantRow& plant_row(PlantKind k) {
  for (const auto& r : kPlants)
    if (r.kind == k) return r;
  throw std::logic_error("no plant row");
}
const ControllerRow& controller_row(ControllerType t) {
  for (const auto& r : kControllers)
    if (r.type == t) return r;
  throw std::logic_error("no controller row");
}

const char* name_of(VehicleModel v) { return row_of(std::span<const Named<VehicleModel>>(kVehicleModels), v).name; }
const char* name_of(PlantKind v) { return plant_row(v).name; }
const char* name_of(ControllerType v) { return controller_row(v).name; }

std::optional<ControllerType> controller_named(std::string_view name) {
  const auto* r = find_named(controller_names(), name);
  return r ? std::optional<ControllerType>(r->value) : std::nullopt;
}

std::string controller_list(const char* sep) { return names_of(controller_names(), sep); }

}  // namespace tl
