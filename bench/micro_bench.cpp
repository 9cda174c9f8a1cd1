// Micro-benchmarks (Google Benchmark): one tire evaluation, one controller tick,
// one physics tick of each plant, one whole simulation tick. Built on demand
// (`cmake --build build --target benchmarks`), never run as tests.
//   build/bench/tl_micro_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "tractionlab/controllers/adaptive_smc.hpp"
#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/simulation.hpp"
#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/magic_formula.hpp"

namespace {

tl::Scenario paper(const std::vector<std::string>& sets = {}, const char* file = "paper/elhadri-braking.yaml") {
  std::vector<tl::Override> ov;
  for (const auto& s : sets) ov.push_back(tl::parse_override(s));
  return tl::load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/" + file, ov);
}

// Slip values swept so that the branch predictor and the sin/atan paths see a realistic mix.
double slip_at(std::size_t i) { return -0.5 + 1.0 * static_cast<double>(i % 1000) / 1000.0; }

void BM_TireLongitudinal(benchmark::State& st) {
  const tl::Scenario sc = paper();
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(tl::tire::fx(sc.tire.lon, slip_at(i++), 4000.0, 0.8));
}
BENCHMARK(BM_TireLongitudinal);

void BM_TireCombined(benchmark::State& st) {
  const tl::Scenario sc = paper();
  const tl::tire::LateralParams lat{};
  tl::tire::CombinedParams c{};
  c.method = static_cast<tl::tire::Combination>(st.range(0));
  std::size_t i = 0;
  for (auto _ : st) {
    const double s = slip_at(i++);
    benchmark::DoNotOptimize(tl::tire::combined_forces(sc.tire.lon, lat, c, s, 0.05 * s, 4000.0, 0.8));
  }
}
BENCHMARK(BM_TireCombined)->Arg(0)->Arg(1)->ArgNames({"method"});  // 0 friction ellipse, 1 weighting functions

// The same with the peak slips found once (combined_peaks), as the car calls it.
void BM_TireCombinedPeaks(benchmark::State& st) {
  const tl::Scenario sc = paper();
  const tl::tire::LateralParams lat{};
  tl::tire::CombinedParams c{};
  c.method = static_cast<tl::tire::Combination>(st.range(0));
  const tl::tire::CombinedPeaks peaks = tl::tire::combined_peaks(sc.tire.lon, lat);
  std::size_t i = 0;
  for (auto _ : st) {
    const double s = slip_at(i++);
    benchmark::DoNotOptimize(tl::tire::combined_forces(sc.tire.lon, lat, c, peaks, s, 0.05 * s, 4000.0, 0.8));
  }
}
BENCHMARK(BM_TireCombinedPeaks)->Arg(0)->Arg(1)->ArgNames({"method"});

void BM_ControllerTick(benchmark::State& st) {
  const tl::Scenario sc = paper();
  tl::ctrl::AdaptiveSmc c(sc.controller.smc);
  tl::ctrl::WheelMeasurement m;
  m.v = 20.0;
  m.brake_demand = 2500.0;
  std::size_t i = 0;
  for (auto _ : st) {
    m.t = 1.5 + 1e-3 * static_cast<double>(i % 2000);  // inside the active window [1.1, 3.6]
    m.wheel_speed = m.v * (1.0 - 0.15 - 0.02 * slip_at(i++));
    benchmark::DoNotOptimize(c.update(m, 1e-3));
  }
}
BENCHMARK(BM_ControllerTick);

void BM_PlantStep(benchmark::State& st, const char* plant) {
  // Cruising at 24 m/s (the drive torque of kCruise below holds the speed).
  const tl::Scenario sc = paper({std::string("sim.plant=") + plant});
  auto p = tl::make_plant(sc);
  const std::vector<tl::WheelActuation> act(p->state().wheels.size(), tl::WheelActuation{0.0, 84.2});
  for (auto _ : st) {
    p->step(act, 0.0, sc.sim.dt);
    benchmark::DoNotOptimize(p->state().x);
  }
  st.counters["x_real_time"] = benchmark::Counter(static_cast<double>(st.iterations()) * sc.sim.dt, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_PlantStep, bullet, "bullet");
BENCHMARK_CAPTURE(BM_PlantStep, bullet_hinge, "bullet_hinge");
BENCHMARK_CAPTURE(BM_PlantStep, ode, "ode");

// The car (scenarios/car/straight-dry-abs.yaml, 100 km/h): four wheel bodies, combined-slip tires, brake torques held.
void BM_CarPlantStep(benchmark::State& st) {
  const tl::Scenario sc = tl::load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/car/straight-dry-abs.yaml");
  auto p = tl::make_plant(sc);
  const std::vector<tl::WheelActuation> act(p->state().wheels.size(), tl::WheelActuation{0.0, 0.0});
  for (auto _ : st) {
    p->step(act, 0.0, sc.sim.dt);
    benchmark::DoNotOptimize(p->state().x);
  }
  st.counters["x_real_time"] = benchmark::Counter(static_cast<double>(st.iterations()) * sc.sim.dt, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CarPlantStep);

// Cruising at 24 m/s for as long as the benchmark runs: the drive torque 84.2 N m
// balances the paper plant's resistances there, r (2 F_rr + F_air) = 0.3 (2 x 53.9
// + 172.8) N m (the paper's rolling-resistance form charges F_rr twice), so every
// tick is a rolling one. (Coasting instead slows to rest within minutes of
// simulated time, and a benchmark then times a car at rest whose speed decays
// through denormal numbers.)
const std::vector<std::string> kCruise = {"sim.duration=1e6", "driver.brake_torque=0", "driver.drive_torque=84.2",
                                          "expect={}"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The whole tick of Simulation::step (driver, controller, plant, metrics), no CSV.
void BM_SimulationStep(benchmark::State& st, const char* plant) {
  const tl::Scenario sc = paper(with(kCruise, {std::string("sim.plant=") + plant}));
  tl::Simulation sim(sc, nullptr);
  for (auto _ : st) {
    sim.step();
    benchmark::DoNotOptimize(sim.t());
  }
  st.counters["x_real_time"] = benchmark::Counter(static_cast<double>(st.iterations()) * sc.sim.dt, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_SimulationStep, bullet, "bullet");
BENCHMARK_CAPTURE(BM_SimulationStep, bullet_hinge, "bullet_hinge");
BENCHMARK_CAPTURE(BM_SimulationStep, ode, "ode");

// The same tick with the CSV written to a file (/dev/null: the formatting and the
// stream, not the disk), a row every 1 / rate s (1000 Hz: every 1 ms step).
void BM_SimulationStepCsv(benchmark::State& st) {
  const tl::Scenario sc = paper(with(kCruise, {"sim.output_rate=" + std::to_string(st.range(0))}));
  std::ofstream csv("/dev/null", std::ios::binary);
  tl::Simulation sim(sc, &csv);
  for (auto _ : st) {
    sim.step();
    benchmark::DoNotOptimize(sim.t());
  }
  st.counters["x_real_time"] = benchmark::Counter(static_cast<double>(st.iterations()) * sc.sim.dt, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulationStepCsv)->Arg(1000)->Arg(100)->ArgNames({"rate_hz"});

// The paper's manoeuvre (scenarios/paper/elhadri-braking.yaml, 4 s, the law active
// from 1.1 s to 3.6 s), whole runs: simulation set-up, every tick, the metrics and
// the CSV (rate_hz 0: none) into /dev/null; the scenario file is parsed once
// outside the loop (the process start and YAML parse, ~10 ms, are in whole_run.sh).
void paper_runs(benchmark::State& st, const char* file) {
  const long rate = st.range(0);
  const tl::Scenario sc = rate > 0 ? paper({"sim.output_rate=" + std::to_string(rate)}, file) : paper({}, file);
  std::ofstream csv("/dev/null", std::ios::binary);
  double simulated = 0.0;
  for (auto _ : st) {
    tl::Simulation sim(sc, rate > 0 ? &csv : nullptr);
    sim.run();
    simulated += sim.t();
    benchmark::DoNotOptimize(sim.t());
  }
  st.counters["x_real_time"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
void BM_PaperRun(benchmark::State& st) { paper_runs(st, "paper/elhadri-braking.yaml"); }
BENCHMARK(BM_PaperRun)->Arg(0)->Arg(1000)->Arg(100)->ArgNames({"rate_hz"});

// The same manoeuvre with the MF 6.1 tire (issue 11: at least 3000x real time with CSV at
// 100 Hz); the .tir file is read once, outside the loop, as the scenario is.
void BM_PaperRunTir(benchmark::State& st) { paper_runs(st, "paper/elhadri-braking-tir.yaml"); }
BENCHMARK(BM_PaperRunTir)->Arg(0)->Arg(100)->ArgNames({"rate_hz"});

// What a run pays before its first tick once the scenario is parsed: the
// simulation (a copy of the scenario, the plant, driver, controllers, metrics).
void BM_SimulationSetUp(benchmark::State& st, const char* file) {
  const tl::Scenario sc = tl::load_scenario(std::string(TL_SOURCE_DIR) + "/scenarios/" + file);
  for (auto _ : st) {
    tl::Simulation sim(sc, nullptr);
    benchmark::DoNotOptimize(sim.t());
  }
}
BENCHMARK_CAPTURE(BM_SimulationSetUp, quarter_car, "paper/elhadri-braking.yaml");
BENCHMARK_CAPTURE(BM_SimulationSetUp, car, "car/straight-dry-abs.yaml");

}  // namespace

BENCHMARK_MAIN();
