#include "tractionlab/study/sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "tractionlab/io/format.hpp"

namespace tl::sweep {

using io::shortest;

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t sample_seed(std::uint64_t S, long j) {
  std::uint64_t st = S ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(j + 1));
  return splitmix64(st);
}

namespace {

std::string pad(long i, int width) {
  std::string s = std::to_string(i);
  if (static_cast<int>(s.size()) < width) s.insert(0, static_cast<std::size_t>(width) - s.size(), '0');
  return s;
}

int id_width(long count) {
  int d = 1;
  for (long n = std::max(0L, count - 1); n >= 10; n /= 10) ++d;
  return std::max(4, d);
}

double uniform01(std::uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<Override> RunSpec::overrides() const {
  std::vector<Override> o;
  for (const auto& [k, v] : values) {
    if (k == "arm") {
      if (v == "off") {
        o.push_back({"controller.type", "none"});
        o.push_back({"expect", "{}"});  // the bounds describe the controlled run (as in `compare`)
      }
    } else {
      o.push_back({k, v});
    }
  }
  return o;
}

std::vector<std::string> columns(const SweepSpec& spec) {
  std::vector<std::string> c;
  for (const auto& g : spec.grid) c.push_back(g.key);
  for (const auto& v : spec.vary) c.push_back(v.key);
  if (spec.compare) c.push_back("arm");
  return c;
}

Expansion::Expansion(const SweepSpec& spec) : spec_(&spec) {
  if (spec.samples == 0) throw SweepError("--samples 0: zero samples (expected N >= 1)");
  if (spec.samples > 0 && spec.vary.empty())
    throw SweepError("--samples " + std::to_string(spec.samples) + ": nothing to draw (expected at least one --vary key=distribution)");
  if (spec.samples < 0 && !spec.vary.empty())
    throw SweepError("--vary " + spec.vary.front().key + "=" + spec.vary.front().dist.spec + ": needs --samples N");
  if (spec.grid.empty() && spec.samples < 0 && !spec.compare)
    throw SweepError("nothing to sweep (expected --grid, --samples N with --vary, or --compare)");
  std::set<std::string> keys;
  for (const auto& k : columns(spec))
    if (!keys.insert(k).second) throw SweepError("key '" + k + "' is varied twice (expected each key in one --grid or --vary)");

  points_ = 1;
  for (const auto& g : spec.grid) {
    if (g.values.empty()) throw SweepError("--grid " + g.spec + ": empty range");
    points_ *= static_cast<long>(g.values.size());
    if (points_ > 10000000) throw SweepError("more than 1e7 grid points");
  }
  samples_ = std::max(1L, spec.samples);
  arms_ = spec.compare ? 2 : 1;
  long total = 0;
  if (__builtin_mul_overflow(points_, samples_, &total) || __builtin_mul_overflow(total, static_cast<long>(arms_), &total) ||
      total > kMaxRuns)
    throw SweepError((spec.samples > 0 ? "--samples " + std::to_string(spec.samples) + ": " : std::string()) + "the sweep has " +
                     (total > 0 && total <= kMaxRuns * 1000 ? std::to_string(total) : std::string("more than 1e12")) +
                     " runs (expected at most 1e9 runs: grid points x samples" + (spec.compare ? " x 2 arms" : "") + ")");
  size_ = static_cast<std::size_t>(total);
  wp_ = id_width(points_);
  ws_ = id_width(samples_);
}

// Position i in id order: the grid point slowest, then the sample, then the arm
// ("off" sorts before "on"); the ids' zero padding makes that the ids' sort order.
RunSpec Expansion::at(std::size_t i) const {
  const SweepSpec& spec = *spec_;
  const long arm = static_cast<long>(i % static_cast<std::size_t>(arms_));
  const long j = static_cast<long>((i / static_cast<std::size_t>(arms_)) % static_cast<std::size_t>(samples_));
  const long p = static_cast<long>(i / static_cast<std::size_t>(arms_) / static_cast<std::size_t>(samples_));
  RunSpec r;
  r.values.resize(spec.grid.size());
  long rest = p;
  for (std::size_t k = spec.grid.size(); k-- > 0;) {  // row-major: the last axis fastest
    const long n = static_cast<long>(spec.grid[k].values.size());
    r.values[k] = {spec.grid[k].key, spec.grid[k].values[static_cast<std::size_t>(rest % n)]};
    rest /= n;
  }
  std::string id;
  if (!spec.grid.empty()) id = "p" + pad(p, wp_);
  if (spec.samples > 0) {
    id += (id.empty() ? "s" : "-s") + pad(j, ws_);
    r.seed = sample_seed(spec.seed, j);
    // The sample's draws, in --vary order, from the sample's own generator.
    std::uint64_t st = r.seed;
    for (const auto& va : spec.vary) {
      const Distribution& d = va.dist;
      std::string v;
      if (d.kind == Distribution::Kind::Uniform) {
        v = shortest(d.a + (d.b - d.a) * uniform01(st));
      } else if (d.kind == Distribution::Kind::Normal) {
        const double u1 = 1.0 - uniform01(st), u2 = uniform01(st);  // u1 in (0, 1]
        v = shortest(d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
      } else {
        const auto n = d.choices.size();
        v = d.choices[std::min(n - 1, static_cast<std::size_t>(uniform01(st) * static_cast<double>(n)))];
      }
      r.values.push_back({va.key, v});
    }
  }
  if (spec.compare) {
    const char* a = arm == 0 ? "off" : "on";
    id = id.empty() ? a : id + "-" + a;
    r.values.push_back({"arm", a});
  }
  r.id = id;
  return r;
}

std::vector<RunSpec> expand(const SweepSpec& spec) {
  const Expansion e(spec);
  std::vector<RunSpec> runs;
  runs.reserve(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) runs.push_back(e.at(i));
  return runs;
}

void validate(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs) {
  for (const auto& r : runs) validate_run(spec, scenario_text, r);
}

void validate_run(const SweepSpec& spec, const std::string& scenario_text, const RunSpec& r) {
  {
    std::vector<Override> ov = spec.sets;
    for (auto& o : r.overrides()) ov.push_back(o);
    try {
      (void)load_scenario_text(scenario_text, spec.file, ov);
    } catch (const ScenarioError& e) {
      throw SweepError("sweep run " + r.id + ": " + e.what());
    }
  }
}

void validate_run(const SweepSpec& spec, const ParsedScenario& parsed, const RunSpec& r) {
  std::vector<Override> ov = spec.sets;
  for (auto& o : r.overrides()) ov.push_back(o);
  try {
    // A run that changes only numbers from the run checked before (each decided by its
    // key's own check) is valid without a load; any other is loaded (its message).
    if (!parsed.known_valid(ov)) (void)parsed.check_load(ov);
  } catch (const ScenarioError& e) {
    throw SweepError("sweep run " + r.id + ": " + e.what());
  }
}

}  // namespace tl::sweep
