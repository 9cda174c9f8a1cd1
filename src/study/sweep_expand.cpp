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

std::vector<RunSpec> expand(const SweepSpec& spec) {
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

  long points = 1;
  for (const auto& g : spec.grid) {
    if (g.values.empty()) throw SweepError("--grid " + g.spec + ": empty range");
    points *= static_cast<long>(g.values.size());
    if (points > 10000000) throw SweepError("more than 1e7 grid points");
  }
  const long samples = std::max(1L, spec.samples);
  const int wp = id_width(points), ws = id_width(samples);

  // Draws of every sample, in --vary order, from the sample's own generator.
  std::vector<std::vector<std::string>> draws(static_cast<std::size_t>(samples));
  if (spec.samples > 0) {
    for (long j = 0; j < samples; ++j) {
      std::uint64_t st = sample_seed(spec.seed, j);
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
        draws[static_cast<std::size_t>(j)].push_back(v);
      }
    }
  }

  std::vector<RunSpec> runs;
  runs.reserve(static_cast<std::size_t>(points * samples * (spec.compare ? 2 : 1)));
  for (long p = 0; p < points; ++p) {
    std::vector<std::pair<std::string, std::string>> gv(spec.grid.size());
    long rest = p;
    for (std::size_t k = spec.grid.size(); k-- > 0;) {  // row-major: the last axis fastest
      const long n = static_cast<long>(spec.grid[k].values.size());
      gv[k] = {spec.grid[k].key, spec.grid[k].values[static_cast<std::size_t>(rest % n)]};
      rest /= n;
    }
    for (long j = 0; j < samples; ++j) {
      RunSpec r;
      std::string id;
      if (!spec.grid.empty()) id = "p" + pad(p, wp);
      if (spec.samples > 0) id += (id.empty() ? "s" : "-s") + pad(j, ws);
      r.seed = spec.samples > 0 ? sample_seed(spec.seed, j) : 0;
      r.values = gv;
      for (std::size_t k = 0; k < spec.vary.size(); ++k)
        r.values.push_back({spec.vary[k].key, draws[static_cast<std::size_t>(j)][k]});
      if (!spec.compare) {
        r.id = id;
        runs.push_back(r);
        continue;
      }
      for (const char* arm : {"on", "off"}) {
        RunSpec a = r;
        a.id = id.empty() ? arm : id + "-" + arm;
        a.values.push_back({"arm", arm});
        runs.push_back(std::move(a));
      }
    }
  }
  std::sort(runs.begin(), runs.end(), [](const RunSpec& x, const RunSpec& y) { return x.id < y.id; });
  return runs;
}

void validate(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs) {
  for (const auto& r : runs) {
    std::vector<Override> ov = spec.sets;
    for (auto& o : r.overrides()) ov.push_back(o);
    try {
      (void)load_scenario_text(scenario_text, spec.file, ov);
    } catch (const ScenarioError& e) {
      throw SweepError("sweep run " + r.id + ": " + e.what());
    }
  }
}

}  // namespace tl::sweep
