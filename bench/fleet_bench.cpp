// How the car's cost grows with the number of vehicles in one world (issue 4):
// n = 1, 4, 16 cars of scenarios/car/straight-dry-abs.yaml (the sedan braking
// from 100 km/h with ABS on every wheel: the scenario's driver and controllers),
// 10 s at 1 ms, all in one Bullet world (tractionlab::CarFleet), against the same
// n cars each in its own world. Prints Markdown rows: wall time, time per car-step,
// x real time per car.
//   build/bench/tl_fleet_bench [duration_s=10]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "tractionlab/plant/car_fleet.hpp"
#include "tractionlab/sim/driver.hpp"
#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/simulation.hpp"

namespace {

// Driver and ABS for one car: the scenario's, ticking at the physics rate.
struct Control {
  explicit Control(const tl::Scenario& sc) : driver(sc) {
    for (int i = 0; i < 4; ++i) ctrl.push_back(tl::make_controller(sc, i));
  }
  double tick(const tl::PlantState& s, double dt, tl::WheelActuation* act) {
    driver.demand(s.t, s, dt, demand);
    for (std::size_t i = 0; i < 4; ++i) {
      tl::ctrl::WheelMeasurement m;
      m.t = s.t;
      m.v = s.wheels[i].ground_speed;
      m.wheel_speed = s.wheels[i].speed;
      m.brake_demand = demand.wheels[i].brake;
      m.drive_demand = demand.wheels[i].drive;
      const tl::ctrl::WheelCommand c = ctrl[i]->update(m, dt);
      act[i] = tl::WheelActuation{c.brake_torque, c.drive_torque};
    }
    return demand.steer;
  }
  tl::Driver driver;
  tl::DriverDemand demand;
  std::vector<std::unique_ptr<tl::ctrl::WheelController>> ctrl;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 10.0;
  const tl::Scenario sc = tl::load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/straight-dry-abs.yaml");
  const double dt = sc.sim.dt;
  const long steps = std::lround(duration / dt);
  std::printf("| cars | world | wall | per car-step | x real time per car | final speed car 0 / car n-1 |\n");
  std::printf("|---:|---|---:|---:|---:|---|\n");
  for (int n : {1, 4, 16}) {
    for (int shared = 1; shared >= 0; --shared) {
      std::vector<Control> control;
      for (int i = 0; i < n; ++i) control.emplace_back(sc);
      std::vector<tl::WheelActuation> act(4 * static_cast<std::size_t>(n));
      std::vector<double> steer(static_cast<std::size_t>(n), 0.0);
      std::unique_ptr<tl::CarFleet> fleet;
      std::vector<std::unique_ptr<tl::Plant>> alone;
      if (shared) fleet = std::make_unique<tl::CarFleet>(sc, n, 4.0);
      else
        for (int i = 0; i < n; ++i) alone.push_back(tl::make_plant(sc));
      auto state = [&](int i) -> const tl::PlantState& { return shared ? fleet->state(i) : alone[static_cast<std::size_t>(i)]->state(); };
      const auto t0 = std::chrono::steady_clock::now();
      for (long k = 0; k < steps; ++k) {
        for (int i = 0; i < n; ++i) steer[static_cast<std::size_t>(i)] = control[static_cast<std::size_t>(i)].tick(state(i), dt, &act[4 * static_cast<std::size_t>(i)]);
        if (shared) {
          fleet->step(act, steer, dt);
        } else {
          for (int i = 0; i < n; ++i)
            alone[static_cast<std::size_t>(i)]->step(std::span(act).subspan(4 * static_cast<std::size_t>(i), 4), steer[static_cast<std::size_t>(i)], dt);
        }
      }
      const double wall = seconds_since(t0);
      const double per = wall / (static_cast<double>(steps) * n);
      std::printf("| %d | %s | %.3f s | %.2f us | %.0fx | %.6g / %.6g m/s |\n", n, shared ? "one, shared" : "one each", wall,
                  per * 1e6, dt / per, state(0).v, state(n - 1).v);
      std::fflush(stdout);
    }
  }
}
