// The physics of a sweep's runs alone, to measure what a sweep adds per run
// (issue 15 item 4; bench/sweep_overhead.sh subtracts it from the sweep's CPU time).
// For the first N runs of a Monte Carlo sweep (the same expansion as `sweep`):
//   load:    load_scenario_text with the run's overrides (what a worker did per run
//            before the text was parsed once a worker; that load is printed too),
//   physics: Simulation + run + complete_result (what a run is), no output written.
// Usage: tl_sweep_overhead FILE N SEED KEY=DIST [KEY=DIST...] [--set key=value ...] [--slice I/J] [--physics-only]
// Prints the CPU time per run of each (ms), one process, one core. --slice I/J: only
// the runs I, I+J, ... of the first N (J processes side by side, as a sweep's -jJ
// workers share the machine: bench/sweep_overhead.sh); --physics-only: the physics
// line alone (no load, parse or clone figures).
#include <ctime>
#include <cstdio>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tractionlab/io/read_file.hpp"
#include "tractionlab/study/execute_run.hpp"
#include "tractionlab/study/sweep_spec.hpp"

namespace {
double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: tl_sweep_overhead FILE N SEED KEY=DIST... [--set key=value ...]\n");
    return 2;
  }
  tl::sweep::SweepSpec spec;
  spec.file = argv[1];
  spec.samples = std::stol(argv[2]);
  spec.seed = std::stoull(argv[3]);
  std::size_t slice = 0, slices = 1;
  bool physics_only = false;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc) spec.sets.push_back(tl::parse_override(argv[++i]));
    else if (a == "--slice" && i + 1 < argc) {
      const std::string s = argv[++i];
      const auto slash = s.find('/');
      if (slash == std::string::npos) {
        std::fprintf(stderr, "--slice %s: expected I/J\n", s.c_str());
        return 2;
      }
      slice = std::stoul(s.substr(0, slash));
      slices = std::stoul(s.substr(slash + 1));
      if (slices == 0 || slice >= slices) {
        std::fprintf(stderr, "--slice %s: expected 0 <= I < J\n", s.c_str());
        return 2;
      }
    } else if (a == "--physics-only") physics_only = true;
    else spec.vary.push_back(tl::sweep::parse_vary(a));
  }
  const std::string text = tl::io::read_file(spec.file);
  const tl::sweep::Expansion e(spec);
  double load = 0.0, physics = 0.0, sink = 0.0;
  std::size_t runs = 0;
  for (std::size_t i = slice; i < e.size(); i += slices) {
    ++runs;
    const tl::sweep::RunSpec r = e.at(i);
    std::vector<tl::Override> ov = spec.sets;
    for (auto& o : r.overrides()) ov.push_back(o);
    const double t0 = cpu_s();
    const tl::Scenario sc = tl::load_scenario_text(text, spec.file, ov);
    const double t1 = cpu_s();
    tl::Simulation sim(sc, nullptr);
    sim.run();
    const tl::RunResult res = tl::complete_result(sim);
    const double t2 = cpu_s();
    load += t1 - t0;
    physics += t2 - t1;
    if (auto it = res.metrics.find("stopping_distance_m"); it != res.metrics.end() && it->second) sink += *it->second;
  }
  const double n = static_cast<double>(runs);
  if (physics_only) {
    std::printf("runs %zu  physics %.4f ms/run  (checksum %.6g)\n", runs, 1e3 * physics / n, sink);
    return 0;
  }
  // The scenario text's YAML parse alone, and a clone of the parsed tree.
  // A load as a sweep's worker does it: the text parsed once (ParsedScenario), a
  // clone of the tree with the run's overrides read a run.
  double parsed_load = 0.0;
  {
    const tl::ParsedScenario parsed(text, spec.file);
    for (std::size_t i = 0; i < e.size(); ++i) {
      std::vector<tl::Override> ov = spec.sets;
      for (auto& o : e.at(i).overrides()) ov.push_back(o);
      const double t0 = cpu_s();
      const tl::Scenario sc = parsed.load(ov);
      parsed_load += cpu_s() - t0;
      sink += sc.vehicle.mass;
    }
  }
  std::printf("a load from the text parsed once (ParsedScenario::load) %.4f ms/run\n", 1e3 * parsed_load / static_cast<double>(e.size()));
  double parse = 0.0, clone = 0.0;
  {
    const double t0 = cpu_s();
    for (std::size_t i = 0; i < e.size(); ++i) {
      YAML::Node node = YAML::Load(text);
      sink += static_cast<double>(node.size());
    }
    const double t1 = cpu_s();
    const YAML::Node root = YAML::Load(text);
    for (std::size_t i = 0; i < e.size(); ++i) {
      YAML::Node node = YAML::Clone(root);
      sink += static_cast<double>(node.size());
    }
    parse = t1 - t0;
    clone = cpu_s() - t1;
  }
  const double all = static_cast<double>(e.size());
  std::printf("yaml parse of the text %.4f ms/run, clone of the tree %.4f ms/run\n", 1e3 * parse / all, 1e3 * clone / all);
  std::printf("runs %zu  load %.4f ms/run  physics %.4f ms/run  (checksum %.6g)\n", runs, 1e3 * load / n, 1e3 * physics / n, sink);
  return 0;
}
