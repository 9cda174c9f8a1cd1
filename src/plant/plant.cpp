#include "tractionlab/plant/plant.hpp"

#include "plants.hpp"

namespace tl {

std::unique_ptr<Plant> make_plant(const Scenario& sc) {
  if (sc.vehicle.model == "car") return make_bullet_car(sc);
  if (sc.sim.plant == "ode") return std::make_unique<OdePlant>(sc);
  return make_bullet_quarter_car(sc);
}

}  // namespace tl
