// Loads the paper scenario through the installed headers and libraries, runs it
// and checks its expectations and one metric. Usage: consumer SCENARIO.yaml
#include <cstdio>
#include <exception>

#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/simulation.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml\n", argv[0]);
    return 2;
  }
  try {
    const tl::Scenario sc = tl::load_scenario(argv[1]);
    tl::Simulation sim(sc, nullptr);
    sim.run();
    const tl::RunResult r = sim.result();
    const auto band = r.metrics.find("slip_band_fraction");
    if (band == r.metrics.end() || !band->second) {
      std::fprintf(stderr, "no slip_band_fraction metric\n");
      return 1;
    }
    std::printf("%s: %ld steps, slip_band_fraction %.4f, status %d\n", sc.name.c_str(), r.steps, *band->second,
                static_cast<int>(r.status));
    // The paper scenario's bounds (lock_time_active_s 0, slip_band_fraction >= 0.9).
    return (r.status == tl::RunStatus::Ok && *band->second >= 0.9) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
