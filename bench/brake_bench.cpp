// The hydraulic brake modulator's cost (docs/brakes.md; Google Benchmark, built on
// demand with `cmake --build build --target benchmarks`, never run as a test):
//   build/bench/tl_brake_bench [--benchmark_filter=...]
// BM_ModulatorStep: one wheel's inner pressure loop and step, the request switching
// every 50 steps (build, hold and dump all taken). BM_CarAbsStep: one whole
// Simulation::step of the car's ABS stop (scenarios/car/straight-dry-abs.yaml, no CSV,
// no adhesion runs), torque actuator against the hydraulic modulator; a stop that ends
// starts again (the set-up is not timed).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/brake_actuator.hpp"
#include "tractionlab/sim/simulation.hpp"

namespace {

void BM_ModulatorStep(benchmark::State& st) {
  tl::HydraulicSpec h;
  tl::HydraulicWheel w(h, 2500.0 / h.max_pressure, 0.001);
  long i = 0;
  for (auto _ : st) {
    const double req = (i++ / 50) % 3 == 0 ? 9.0e6 : (i / 50) % 3 == 1 ? 2.0e6 : 5.0e6;
    w.track(req, 1.5e7, 0.001);
    w.step(1.5e7, 0.001);
    benchmark::DoNotOptimize(w.pressure());
  }
}
BENCHMARK(BM_ModulatorStep);

void BM_CarAbsStep(benchmark::State& st) {
  const char* act = st.range(0) ? "hydraulic" : "torque";
  const tl::Scenario sc = tl::load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/straight-dry-abs.yaml",
                                            {tl::parse_override("metrics.adhesion_utilisation=false"),
                                             tl::parse_override(std::string("brakes.actuator=") + act),
                                             tl::parse_override("expect={}")});
  auto sim = std::make_unique<tl::Simulation>(sc, nullptr);
  for (auto _ : st) {
    if (sim->done()) {
      st.PauseTiming();
      sim = std::make_unique<tl::Simulation>(sc, nullptr);
      st.ResumeTiming();
    }
    sim->step();
    benchmark::DoNotOptimize(sim->t());
  }
  st.SetLabel(act);
}
BENCHMARK(BM_CarAbsStep)->Arg(0)->Arg(1)->ArgNames({"hydraulic"});

}  // namespace

BENCHMARK_MAIN();
