// libFuzzer target over the scenario loader (TL_FUZZ=ON, Clang; tests/fuzz/run.sh).
//
// The input is a scenario file's text, optionally followed by a line that is
// exactly `#@set` and then one `--set` override per line (key.path=value):
//
//   name: x
//   ...
//   #@set
//   road.mu=0.3
//
// Each override goes through tl::parse_override, then everything through
// tl::load_scenario_text(text, "fuzz.yaml", overrides). A tl::ScenarioError is
// the loader saying no, as it should to bad input; any other exception (it leaves
// this function: std::terminate), a sanitizer report, a crash or a hang is a
// finding. Two more checks on a scenario that loaded:
//  - its road answers at positions and times a run reaches first (0..100 m, 0..10 s,
//    and each friction area from its first corner): what the simulation asks first;
//  - its name keeps results/<name> (the CLI's default output folder) inside results/.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "tractionlab/scenario/scenario.hpp"

namespace {

constexpr std::string_view kSetLine = "#@set";

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario: %s: %s\n", what, detail.c_str());
  std::abort();
}

double probe_road(const tl::Road& road) {
  double sum = 0.0;
  for (const double t : {0.0, 1.0, 10.0}) {
    for (const double x : {0.0, 1.0, 10.0, 100.0}) {
      for (const double y : {-1.0, 0.0, 1.0}) sum += road.mu(t, x, y);
    }
  }
  for (const tl::FrictionArea& a : road.areas) {
    for (const double dx : {0.0, 0.5, 1.0, 10.0}) sum += road.mu(0.0, a.x0 + dx, a.y0 + dx);
  }
  return sum;
}

bool name_stays_inside(const std::string& name) {
  const std::filesystem::path p(name);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) return false;
  for (const auto& part : p) {
    if (part == "..") return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  std::string text;
  std::vector<std::string> sets;
  bool in_sets = false;
  std::size_t pos = 0;
  while (pos < in.size()) {
    std::size_t end = in.find('\n', pos);
    if (end == std::string_view::npos) end = in.size();
    const std::string_view line = in.substr(pos, end - pos);
    if (in_sets) {
      sets.emplace_back(line);
    } else if (line == kSetLine) {
      in_sets = true;
    } else {
      text.append(line);
      if (end < in.size()) text.push_back('\n');
    }
    pos = end + 1;
  }
  try {
    std::vector<tl::Override> overrides;
    overrides.reserve(sets.size());
    for (const std::string& s : sets) overrides.push_back(tl::parse_override(s));
    const tl::Scenario sc = tl::load_scenario_text(text, "fuzz.yaml", overrides);
    volatile double sink = probe_road(sc.road);
    (void)sink;
    if (!name_stays_inside(sc.name)) finding("a loaded name leaves results/", "name: " + sc.name);
  } catch (const tl::ScenarioError&) {
    // rejected with a message: the contract
  }
  return 0;
}
