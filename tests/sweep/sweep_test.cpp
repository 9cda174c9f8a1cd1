// Sweep expansion: grid ranges and lists, distributions with seeds, stable ids,
// shards, and the messages for bad sweep input.
#include "tractionlab/study/sweep.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

namespace tl::sweep {
namespace {

std::string paper_text() {
  std::ifstream in(std::string(TL_SOURCE_DIR) + "/scenarios/paper/elhadri-braking.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const SweepError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SweepGrid, RangeIsInclusiveAndHasNoAccumulatedError) {
  const GridAxis g = parse_grid("road.mu=0.2:1.0:0.1");
  EXPECT_EQ(g.key, "road.mu");
  const std::vector<std::string> want = {"0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1"};
  EXPECT_EQ(g.values, want);
  // 0.1 summed ten times is 0.9999999999999999: the last value must still be there, printed as 1.
  const GridAxis h = parse_grid("x=0:1:0.1");
  ASSERT_EQ(h.values.size(), 11u);
  EXPECT_EQ(h.values.back(), "1");
  EXPECT_EQ(h.values[3], "0.3");  // not 0.30000000000000004
  EXPECT_EQ(parse_grid("x=0:0.3:0.1").values.size(), 4u);  // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(parse_grid("x=1:1:0.5").values, std::vector<std::string>{"1"});
  EXPECT_EQ(parse_grid("x=1:0:-0.5").values, (std::vector<std::string>{"1", "0.5", "0"}));
  EXPECT_EQ(parse_grid("x=1e-3:3e-3:1e-3").values, (std::vector<std::string>{"0.001", "0.002", "0.003"}));
  EXPECT_EQ(parse_grid("x=0:1:0.4").values, (std::vector<std::string>{"0", "0.4", "0.8"}));  // b not on the grid
}

TEST(SweepGrid, ListsKeepYamlValuesWhole) {
  EXPECT_EQ(parse_grid("controller.model_error=0,0.25,0.5").values, (std::vector<std::string>{"0", "0.25", "0.5"}));
  EXPECT_EQ(parse_grid("road.mu=[[0,0.8],[2,0.4]],0.3").values, (std::vector<std::string>{"[[0,0.8],[2,0.4]]", "0.3"}));
  EXPECT_EQ(parse_grid("sim.plant=bullet, ode").values, (std::vector<std::string>{"bullet", "ode"}));
}

TEST(SweepGrid, BadInputIsNamed) {
  EXPECT_NE(error_of([] { parse_grid("road.mu=1:0.2:0.1"); }).find("empty range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid("road.mu=0:1:0"); }).find("step must not be 0"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid("road.mu=0:x:0.1"); }).find("malformed range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid("road.mu=0:1"); }).find("malformed range"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid("road.mu"); }).find("--grid road.mu: expected key=a:b:step"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid("road.mu=0.2,,0.3"); }).find("empty value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid("road.mu=0.2,0.2"); }).find("given twice"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid("road..mu=0.2"); }).find("empty key"), std::string::npos);
}

TEST(SweepVary, DistributionsParseAndMalformedOnesAreNamed) {
  const VaryAxis u = parse_vary("vehicle.mass=uniform(350,450)");
  EXPECT_EQ(u.key, "vehicle.mass");
  EXPECT_EQ(u.dist.kind, Distribution::Kind::Uniform);
  EXPECT_EQ(u.dist.a, 350);
  EXPECT_EQ(u.dist.b, 450);
  EXPECT_EQ(parse_vary("x=normal(0.25, 0.05)").dist.kind, Distribution::Kind::Normal);
  EXPECT_EQ(parse_vary("sim.plant=choice(bullet,ode)").dist.choices, (std::vector<std::string>{"bullet", "ode"}));
  EXPECT_NE(error_of([] { parse_vary("x=uniform(2,1)"); }).find("needs a < b"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("x=uniform(1)"); }).find("malformed distribution"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("x=uniform(1,2"); }).find("malformed distribution"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("x=normal(0,0)"); }).find("sd > 0"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("x=gauss(0,1)"); }).find("unknown distribution 'gauss'"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("x=choice()"); }).find("empty value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_vary("x=uniform(a,b)"); }).find("two numbers"), std::string::npos);
}

SweepSpec grid_spec() {
  SweepSpec s;
  s.file = "paper.yaml";
  s.grid.push_back(parse_grid("road.mu=0.2:1.0:0.2"));
  s.grid.push_back(parse_grid("controller.model_error=0,0.25,0.5"));
  return s;
}

TEST(SweepExpand, GridIsRowMajorWithStableIds) {
  const auto runs = expand(grid_spec());
  ASSERT_EQ(runs.size(), 15u);
  EXPECT_EQ(runs[0].id, "p0000");
  EXPECT_EQ(runs[14].id, "p0014");
  // The first --grid is the slowest axis.
  EXPECT_EQ(runs[1].values[0].second, "0.2");
  EXPECT_EQ(runs[1].values[1].second, "0.25");
  EXPECT_EQ(runs[3].values[0].second, "0.4");
  EXPECT_EQ(runs[3].values[1].second, "0");
  // Same input, same ids and values.
  const auto again = expand(grid_spec());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].id, again[i].id);
    EXPECT_EQ(runs[i].values, again[i].values);
  }
  EXPECT_EQ(columns(grid_spec()), (std::vector<std::string>{"road.mu", "controller.model_error"}));
}

TEST(SweepExpand, CompareGivesOnAndOffForEveryPoint) {
  SweepSpec s = grid_spec();
  s.compare = true;
  const auto runs = expand(s);
  ASSERT_EQ(runs.size(), 30u);
  EXPECT_EQ(runs[0].id, "p0000-off");
  EXPECT_EQ(runs[1].id, "p0000-on");
  const auto ov = runs[0].overrides();
  bool none = false, cleared = false;
  for (const auto& o : ov) {
    none = none || (o.path == "controller.type" && o.value == "none");
    cleared = cleared || (o.path == "expect" && o.value == "{}");
  }
  EXPECT_TRUE(none);
  EXPECT_TRUE(cleared);
  for (const auto& o : runs[1].overrides()) EXPECT_NE(o.path, "controller.type");
}

TEST(SweepExpand, SamplesAreSeededAndSharedAcrossPoints) {
  SweepSpec s;
  s.file = "paper.yaml";
  s.samples = 50;
  s.seed = 7;
  s.vary.push_back(parse_vary("vehicle.mass=uniform(350,450)"));
  s.vary.push_back(parse_vary("controller.model_error=normal(0.25,0.05)"));
  s.vary.push_back(parse_vary("sim.plant=choice(bullet,ode)"));
  const auto a = expand(s);
  ASSERT_EQ(a.size(), 50u);
  EXPECT_EQ(a[0].id, "s0000");
  EXPECT_EQ(a[49].id, "s0049");
  std::set<std::string> plants;
  double mean_err = 0;
  for (const auto& r : a) {
    const double m = std::stod(r.values[0].second);
    EXPECT_GE(m, 350);
    EXPECT_LT(m, 450);
    mean_err += std::stod(r.values[1].second) / 50;
    plants.insert(r.values[2].second);
    EXPECT_EQ(r.seed, sample_seed(7, std::stol(r.id.substr(1))));
  }
  EXPECT_NEAR(mean_err, 0.25, 0.03);
  EXPECT_EQ(plants.size(), 2u);
  EXPECT_EQ(expand(s)[17].values, a[17].values);  // deterministic
  s.seed = 8;
  EXPECT_NE(expand(s)[17].values, a[17].values);  // and the seed matters
  // With a grid, every point sees the same draws (common random numbers).
  s.seed = 7;
  s.grid.push_back(parse_grid("road.mu=0.4,0.8"));
  const auto g = expand(s);
  ASSERT_EQ(g.size(), 100u);
  EXPECT_EQ(g[0].id, "p0000-s0000");
  EXPECT_EQ(g[50].id, "p0001-s0000");
  EXPECT_EQ(g[3].values[1], g[53].values[1]);
  EXPECT_EQ(g[3].values[1], a[3].values[0]);
}

TEST(SweepExpand, BadCombinationsAreNamed) {
  SweepSpec s;
  s.file = "paper.yaml";
  EXPECT_NE(error_of([&] { expand(s); }).find("nothing to sweep"), std::string::npos);
  s.samples = 0;
  s.vary.push_back(parse_vary("vehicle.mass=uniform(350,450)"));
  EXPECT_NE(error_of([&] { expand(s); }).find("zero samples"), std::string::npos);
  s.samples = -1;
  EXPECT_NE(error_of([&] { expand(s); }).find("needs --samples"), std::string::npos);
  s.samples = 3;
  s.vary.clear();
  EXPECT_NE(error_of([&] { expand(s); }).find("nothing to draw"), std::string::npos);
  SweepSpec t = grid_spec();
  t.grid.push_back(parse_grid("road.mu=0.3,0.4"));
  EXPECT_NE(error_of([&] { expand(t); }).find("varied twice"), std::string::npos);
}

TEST(SweepValidate, UnknownKeyOrBadValueStopsBeforeAnyRun) {
  const std::string text = paper_text();
  SweepSpec s;
  s.file = "paper.yaml";
  s.grid.push_back(parse_grid("road.muu=0.2,0.4"));
  EXPECT_NE(error_of([&] { validate(s, text, expand(s)); }).find("sweep run p0000: --set road.muu=0.2: unknown key 'muu'"),
            std::string::npos);
  SweepSpec t;
  t.file = "paper.yaml";
  t.grid.push_back(parse_grid("road.mu=0.4:-0.4:-0.4"));  // the last value is out of range
  EXPECT_NE(error_of([&] { validate(t, text, expand(t)); }).find("sweep run p0001: --set road.mu=0: 'road.mu' must be > 0"),
            std::string::npos);
  SweepSpec ok = grid_spec();
  EXPECT_NO_THROW(validate(ok, text, expand(ok)));
}

TEST(SweepShard, RoundRobinSlicesCoverEveryRunOnce) {
  std::vector<int> seen(10, 0);
  for (long i = 0; i < 3; ++i)
    for (std::size_t p : shard_positions(10, Shard{i, 3})) ++seen[p];
  for (int c : seen) EXPECT_EQ(c, 1);
  EXPECT_EQ(parse_shard("2/4").index, 2);
  EXPECT_EQ(parse_shard("2/4").count, 4);
  EXPECT_NE(error_of([] { parse_shard("4/4"); }).find("0 <= I < N"), std::string::npos);
  EXPECT_NE(error_of([] { parse_shard("1-4"); }).find("expected I/N"), std::string::npos);
  EXPECT_NE(error_of([] { parse_shard("a/4"); }).find("expected I/N"), std::string::npos);
}

TEST(SweepShard, SlurmArrayEnvironment) {
  ::setenv("SLURM_ARRAY_TASK_ID", "5", 1);
  ::setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "3", 1);  // --array=3-6
  auto sh = shard_from_environment();
  ASSERT_TRUE(sh);
  EXPECT_EQ(sh->index, 2);
  EXPECT_EQ(sh->count, 4);
  ::setenv("SLURM_ARRAY_TASK_MIN", "0", 1);
  EXPECT_NE(error_of([] { shard_from_environment(); }).find("out of range"), std::string::npos);
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_ARRAY_TASK_COUNT");
  ::unsetenv("SLURM_ARRAY_TASK_MIN");
  EXPECT_FALSE(shard_from_environment());
}

// The lazy expansion: position i is expand()'s i-th run, and any count is refused
// with a message (issue 10 item 10: --samples 9223372036854775807 aborted).
TEST(SweepExpansion, AtIsTheSortedExpansion) {
  SweepSpec s;
  s.file = "x.yaml";
  s.grid = {parse_grid("road.mu=0.2:1.0:0.4"), parse_grid("controller.model_error=0,0.5")};
  s.samples = 3;
  s.seed = 9;
  s.vary = {parse_vary("vehicle.mass=uniform(350,450)"), parse_vary("road.slope=choice(0,1)")};
  s.compare = true;
  const auto runs = expand(s);
  const Expansion e(s);
  ASSERT_EQ(e.size(), runs.size());
  ASSERT_EQ(runs.size(), 3u * 2u * 3u * 2u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunSpec r = e.at(i);
    EXPECT_EQ(r.id, runs[i].id);
    EXPECT_EQ(r.seed, runs[i].seed);
    EXPECT_EQ(r.values, runs[i].values);
    if (i) {
      EXPECT_LT(runs[i - 1].id, runs[i].id);
    }
  }
}

TEST(SweepExpansion, AbsurdCountsAreRefused) {
  SweepSpec s;
  s.vary = {parse_vary("vehicle.mass=uniform(350,450)")};
  s.samples = 9223372036854775807L;
  EXPECT_NE(error_of([&] { Expansion e(s); }).find("--samples 9223372036854775807: the sweep has more than 1e12 runs"),
            std::string::npos);
  s.samples = 1000000001;
  EXPECT_NE(error_of([&] { Expansion e(s); }).find("the sweep has 1000000001 runs (expected at most 1e9 runs"), std::string::npos);
  s.samples = 100000000;  // 1e8: a stream, nothing held per run
  const Expansion e(s);
  EXPECT_EQ(e.size(), 100000000u);
  EXPECT_EQ(e.at(99999999).id, "s99999999");
  EXPECT_EQ(e.at(99999999).seed, sample_seed(1, 99999999));
}

TEST(SweepManifest, SameSweepSameBytes) {
  SweepSpec s = grid_spec();
  s.compare = true;
  const std::string a = manifest_json(s, "text", expand(s)), b = manifest_json(s, "text", expand(s));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, manifest_json(s, "other text", expand(s)));  // the scenario's hash is in it
  EXPECT_NE(a.find("\"id\": \"p0014-on\""), std::string::npos);
}

}  // namespace
}  // namespace tl::sweep
