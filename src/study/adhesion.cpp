#include "tractionlab/scenario/registry.hpp"
#include "tractionlab/study/adhesion.hpp"

#include <cmath>

#include "tractionlab/sim/simulation.hpp"

namespace tl {
namespace {

// One run without ABS at `scale` x the driver's brake demand: z from 40 to 20
// km/h, and whether any wheel locked while still above 20 km/h.
struct Probe {
  std::optional<double> z;
  bool locked = false;
};

Probe probe(const Scenario& base, double scale) {
  Scenario sc = base;
  sc.controller.type = sc.controller_rear.type = ControllerType::None;
  sc.expect.clear();
  sc.metrics.adhesion_utilisation = false;
  for (auto& p : sc.driver.brake_torque.points) p.second *= scale;
  for (auto& p : sc.driver.brake_pedal.points) p.second *= scale;
  Simulation sim(sc, nullptr);
  const double v40 = 40.0 / 3.6, v20 = 20.0 / 3.6;
  std::optional<double> t40, t20;
  double prev_t = 0.0, prev_v = 0.0;
  bool first = true;
  Probe out;
  while (!sim.done()) {
    sim.step();
    const PlantState& s = sim.state();
    const double v = std::hypot(s.v, s.vy);
    if (v > v20)
      for (const WheelState& w : s.wheels)
        if (w.speed < 0.05 * v && sim.demand().braking) out.locked = true;
    if (!first) {
      if (!t40 && prev_v > v40 && v <= v40) t40 = prev_t + (s.t - prev_t) * (prev_v - v40) / (prev_v - v);
      if (!t20 && prev_v > v20 && v <= v20) t20 = prev_t + (s.t - prev_t) * (prev_v - v20) / (prev_v - v);
    }
    first = false;
    prev_t = s.t;
    prev_v = v;
    if (t20) break;
  }
  if (t40 && t20 && *t20 > *t40) out.z = 0.566 / (*t20 - *t40);
  return out;
}

// Bisection on the demand scale: the largest scale at which no wheel locks above
// 20 km/h, and the z it gives (12 steps). `prepare` sets the scale into a copy.
template <class Prepare>
std::optional<double> max_z(const Scenario& sc, Prepare prepare, int& runs) {
  std::optional<double> best;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 13; ++i) {
    const double s = i == 0 ? 1.0 : 0.5 * (lo + hi);
    Scenario c = sc;
    prepare(c, s);
    const Probe p = probe(c, 1.0);
    ++runs;
    if (p.locked) {
      hi = s;
    } else {
      if (p.z && (!best || *p.z > *best)) best = p.z;
      if (i == 0) break;  // the full demand does not lock: it is the largest
      lo = s;
    }
  }
  return best;
}

}  // namespace

Adhesion peak_adhesion_without_abs(const Scenario& sc, std::optional<double> z_al) {
  Adhesion a;
  if (!sc.car()) {
    // One wheel: the axle is the vehicle.
    a.k_m = max_z(sc, [](Scenario& c, double s) { for (auto& p : c.driver.brake_torque.points) p.second *= s; }, a.runs);
    return a;
  }
  // The car, as the regulation does it: each axle braked alone, its z_m turned into
  // that axle's k with the static axle loads F1, F2, the CG height h and wheelbase E,
  // then k_M from the dynamic loads at z_AL.
  const CarSpec& car = sc.vehicle.car;
  const double P = sc.vehicle.mass, g = 9.81, E = car.wheelbase, h = car.cg_height;
  const double F1 = P * g * (E - car.cg_to_front) / E, F2 = P * g * car.cg_to_front / E;
  const auto zf = max_z(sc, [](Scenario& c, double s) {
    c.vehicle.car.brake_max_front *= s;
    c.vehicle.car.brake_max_rear = 0.0;
  }, a.runs);
  const auto zr = max_z(sc, [](Scenario& c, double s) {
    c.vehicle.car.brake_max_rear *= s;
    c.vehicle.car.brake_max_front = 0.0;
  }, a.runs);
  if (!zf || !zr || !z_al) return a;
  a.k_front = (*zf * P * g - 0.015 * F2) / (F1 + h / E * *zf * P * g);
  a.k_rear = (*zr * P * g - 0.010 * F1) / (F2 - h / E * *zr * P * g);
  const double f1dyn = F1 + h / E * *z_al * P * g, f2dyn = F2 - h / E * *z_al * P * g;
  a.k_m = (*a.k_front * f1dyn + *a.k_rear * f2dyn) / (P * g);
  return a;
}

}  // namespace tl
