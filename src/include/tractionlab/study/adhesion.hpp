// ECE R13-H Annex 6 adhesion utilisation, epsilon = z_AL / k_M, in the spirit of
// the regulation on a simulated vehicle:
//  - z_AL = 0.849 / t_m, t_m the time from 45 to 15 km/h with the ABS working
//    (the scenario as written; metric z_al);
//  - k_M from separate runs without ABS. Each run scales a brake demand by a
//    factor found by bisection: the largest at which no wheel locks before the
//    speed falls below 20 km/h; such a run gives z_m = 0.566 / t(40 -> 20 km/h).
//    Quarter car: k_M is that z_m. Car, as the regulation (Annex 6, 1.1): each
//    axle braked alone gives z_m,f and z_m,r, then
//      k_f = (z_m,f P g - 0.015 F2) / (F1 + h/E z_m,f P g),
//      k_r = (z_m,r P g - 0.010 F1) / (F2 - h/E z_m,r P g),
//      k_M = (k_f F1dyn + k_r F2dyn) / (P g),  F1dyn = F1 + h/E z_AL P g, F2dyn = F2 - h/E z_AL P g,
//    with F1, F2 the static axle loads, h the CG height, E the wheelbase, P the mass.
#pragma once

#include <optional>

#include "tractionlab/scenario/scenario.hpp"

namespace tl {

struct Adhesion {
  std::optional<double> k_m;      ///< peak braking rate without ABS (no lock), 1 (in g)
  std::optional<double> k_front, k_rear;  ///< car: the axles' k, 1
  int runs = 0;                   ///< runs made
};

/// k_M of the scenario's vehicle and road (bisection on the demand scale); the
/// car needs z_AL of the ABS run for its dynamic axle loads.
Adhesion peak_adhesion_without_abs(const Scenario& sc, std::optional<double> z_al);

}  // namespace tl
