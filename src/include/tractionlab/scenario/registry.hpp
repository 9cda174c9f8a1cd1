// The registries: one row per plant and per controller, with its factory. The
// loader's choices, the factories, the CLI's --controllers whitelist and usage
// text, and `tractionlab schema` read these rows.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "tractionlab/controllers/controller.hpp"
#include "tractionlab/controllers/plugin.hpp"
#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"

namespace tl {

struct PlantRow {
  const char* name;
  PlantKind kind;
  const char* meaning;
  unsigned models;  ///< Applies mask: the vehicle models it can run
  std::unique_ptr<Plant> (*make)(const Scenario&);
};

struct ControllerRow {
  const char* name;
  ControllerType type;
  const char* meaning;
  std::unique_ptr<ctrl::WheelController> (*make)(const Scenario&, const ControllerSpec&, int wheel);
};

std::span<const PlantRow> plants();
std::span<const ControllerRow> controllers();
const PlantRow& plant_row(PlantKind k);
const ControllerRow& controller_row(ControllerType t);
/// The controller type a name (as written in a scenario or --controllers) names.
std::optional<ControllerType> controller_named(std::string_view name);
/// What a plugin instance for `wheel` is created with (the scenario's vehicle, rate and params).
ctrl::PluginSetup plugin_setup(const Scenario& sc, const ControllerSpec& cs, int wheel);
/// "none, adaptive_smc, bang_bang, rule_based, plugin".
std::string controller_list(const char* sep = ", ");

}  // namespace tl
