#include "tractionlab/plant/plant.hpp"

#include "plants.hpp"
#include "tractionlab/scenario/registry.hpp"

namespace tl {

std::unique_ptr<Plant> make_plant(const Scenario& sc) {
  return plant_row(sc.sim.plant).make(sc);
}

}  // namespace tl
