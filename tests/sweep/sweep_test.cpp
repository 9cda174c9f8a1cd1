// Sweep expansion: grid ranges and lists, distributions with seeds, stable ids,
// shards, and the messages for bad sweep input.
#include "tractionlab/study/sweep.hpp"
#include "tractionlab/run/summary.hpp"
#include "tractionlab/sim/metrics.hpp"
#include "tractionlab/study/execute_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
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

// Every legal Slurm array shape (issue 15 item 2): the environment Slurm gives each
// task of --array=SPEC, and the slices must cover every run exactly once.
struct SlurmArray {
  std::vector<long> ids;  // the task ids Slurm starts
  long min, max, step;    // SLURM_ARRAY_TASK_MIN, _MAX, _STEP as Slurm sets them
};

std::vector<Shard> slices_of(const SlurmArray& a) {
  std::vector<Shard> out;
  for (long id : a.ids) {
    ::setenv("SLURM_ARRAY_TASK_ID", std::to_string(id).c_str(), 1);
    ::setenv("SLURM_ARRAY_TASK_COUNT", std::to_string(a.ids.size()).c_str(), 1);
    ::setenv("SLURM_ARRAY_TASK_MIN", std::to_string(a.min).c_str(), 1);
    ::setenv("SLURM_ARRAY_TASK_MAX", std::to_string(a.max).c_str(), 1);
    ::setenv("SLURM_ARRAY_TASK_STEP", std::to_string(a.step).c_str(), 1);
    out.push_back(*shard_from_environment());
  }
  for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_MAX",
                        "SLURM_ARRAY_TASK_STEP"})
    ::unsetenv(v);
  return out;
}

void expect_cover(const SlurmArray& a, std::size_t n_runs, const std::string& what) {
  std::vector<int> seen(n_runs, 0);
  for (const Shard& s : slices_of(a)) {
    EXPECT_EQ(s.count, static_cast<long>(a.ids.size())) << what;
    for (std::size_t p : shard_positions(n_runs, s)) ++seen[p];
  }
  for (std::size_t p = 0; p < n_runs; ++p) EXPECT_EQ(seen[p], 1) << what << ": run " << p;
}

TEST(SweepShard, EverySlurmRangeShape) {
  expect_cover({{0, 1, 2, 3}, 0, 3, 1}, 18, "--array=0-3");
  expect_cover({{0, 2, 4, 6}, 0, 6, 2}, 18, "--array=0-6:2 (the issue's reproduction: 9 of 18 runs were missing)");
  expect_cover({{3, 4, 5, 6}, 3, 6, 1}, 18, "--array=3-6");
  expect_cover({{1, 5, 9}, 1, 9, 4}, 18, "--array=1-10:4 (MAX is the last task, 9)");
  expect_cover({{0, 2, 4, 6}, 0, 6, 2}, 18, "--array=0-6:2%2 (a throttle changes no variable)");
  expect_cover({{7}, 7, 7, 1}, 18, "--array=7 (one task: the whole sweep)");
  expect_cover({{0, 1, 2}, 0, 2, 1}, 2, "more tasks than runs");
  // A task resubmitted alone after a cancel runs as the only task: the whole sweep
  // (resume skips what is complete, a folder another task still writes is locked).
  EXPECT_EQ(slices_of({{4}, 4, 4, 1}).front().index, 0);
}

TEST(SweepShard, SlurmListsWithoutAFormulaAreRefusedWithTheFix) {
  ::setenv("SLURM_ARRAY_TASK_ID", "3", 1);  // --array=1,3,5: Slurm gives MIN 1, MAX 5, STEP 1, COUNT 3
  ::setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  ::setenv("SLURM_ARRAY_TASK_MAX", "5", 1);
  ::setenv("SLURM_ARRAY_TASK_STEP", "1", 1);
  const std::string e = error_of([] { shard_from_environment(); });
  EXPECT_NE(e.find("SLURM_ARRAY_TASK_ID=3, SLURM_ARRAY_TASK_COUNT=3, SLURM_ARRAY_TASK_MIN=1, SLURM_ARRAY_TASK_MAX=5, "
                   "SLURM_ARRAY_TASK_STEP=1: the array's task ids are not a range"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("submit a range instead (--array=0-2, or A-B:S, with %K to throttle), or give each task its slice "
                   "yourself with --shard I/3"),
            std::string::npos)
      << e;
  ::setenv("SLURM_ARRAY_TASK_ID", "4", 1);  // --array=0-6:2 seen by a task off the steps: not a range either
  ::setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  ::setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
  ::setenv("SLURM_ARRAY_TASK_MAX", "7", 1);
  ::setenv("SLURM_ARRAY_TASK_STEP", "2", 1);
  EXPECT_NE(error_of([] { shard_from_environment(); }).find("not a range"), std::string::npos);
  ::setenv("SLURM_ARRAY_TASK_STEP", "0", 1);
  EXPECT_NE(error_of([] { shard_from_environment(); }).find("expected SLURM_ARRAY_TASK_STEP >= 1"), std::string::npos);
  ::setenv("SLURM_ARRAY_TASK_STEP", "x", 1);
  EXPECT_NE(error_of([] { shard_from_environment(); }).find("expected whole numbers"), std::string::npos);
  for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_MAX",
                        "SLURM_ARRAY_TASK_STEP"})
    ::unsetenv(v);
  // A regular list (1,3,5 if Slurm reports STEP 2) is the range 1-5:2.
  expect_cover({{1, 3, 5}, 1, 5, 2}, 10, "--array=1,3,5 with STEP 2");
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


// Slurm's --array syntax for sweep --plan: lists, ranges with steps, a throttle.
TEST(SweepPlan, ArraySpecs) {
  EXPECT_EQ(parse_array_spec("1,3,5"), (std::vector<long>{1, 3, 5}));
  EXPECT_EQ(parse_array_spec("0-6:2,9%4"), (std::vector<long>{0, 2, 4, 6, 9}));
  EXPECT_EQ(parse_array_spec("5,1-3,3"), (std::vector<long>{1, 2, 3, 5}));  // sorted, unique
  EXPECT_NE(error_of([] { parse_array_spec("1,,3"); }).find("'' is not a task id"), std::string::npos);
  EXPECT_NE(error_of([] { parse_array_spec("5-1"); }).find("runs backwards"), std::string::npos);
  EXPECT_NE(error_of([] { parse_array_spec("1-5:0"); }).find("step 0"), std::string::npos);
  EXPECT_NE(error_of([] { parse_array_spec("1-5%0"); }).find("malformed throttle"), std::string::npos);
  EXPECT_EQ(shard_map_text("1,3,5", {1, 3, 5}),
            "# tractionlab shard map (sweep --plan): the slice of each task of --array=1,3,5\narray 1,3,5\ncount 3\n1 0/3\n3 1/3\n5 2/3\n");
}

TEST(SweepStore, ResultsRoundTripThroughThePipeAndTheDatabase) {
  StoredResult r;
  r.status = "expectation_failed";
  r.error = "expectation failed: max_slip = 0.3, bound [null, 0.2]";
  r.metrics.assign(metric_names().size(), std::nullopt);
  r.metrics[0] = -0.0;  // the sign of a zero survives (summary.json prints -0)
  r.metrics[1] = 0.1 + 0.2;
  const StoredResult d = decode_result(encode_result(r));
  EXPECT_EQ(d.status, r.status);
  EXPECT_EQ(d.error, r.error);
  ASSERT_EQ(d.metrics.size(), r.metrics.size());
  EXPECT_TRUE(std::signbit(*d.metrics[0]));
  EXPECT_FALSE(d.metrics[2].has_value());

  const std::string dir = ::testing::TempDir() + "/tl-store-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/store");
  const std::string path = shard_store_path(dir, 0, 1);
  RunSpec run{"s0001", 42, {{"road.mu", "0.5"}}};
  {
    auto st = ShardStore::open_or_create(path, "MANIFEST", {"road.mu"});
    EXPECT_FALSE(st->done(1));
    st->put(1, run, StoredResult{"error", "terminated by signal 9 (Killed)", {}});
    EXPECT_FALSE(st->done(1));  // an error is redone
    st->put(1, run, r);
    EXPECT_TRUE(st->done(1));
  }
  StoreReader rd({dir}, "MANIFEST");
  EXPECT_EQ(rd.databases(), 1u);
  EXPECT_FALSE(rd.get(0, "s0000").has_value());
  const auto got = rd.get(1, "s0001");
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->status, "expectation_failed");
  EXPECT_TRUE(std::signbit(*got->metrics[0]));
  EXPECT_EQ(*got->metrics[1], 0.1 + 0.2);
  EXPECT_FALSE(got->metrics[2].has_value());
  rd.rewind();
  EXPECT_EQ(rd.get(1, "s0009")->status, "error");  // a row of another id
  // Another sweep's manifest: refused, naming the file.
  EXPECT_NE(error_of([&] { ShardStore::open_existing(path, "OTHER"); }).find(path + ": the results of another sweep"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_store("csv"); }).find("--store csv: unknown store (expected folders or sqlite)"), std::string::npos);
}

// Manifest /2 (sqlite): the axes only; read back, its runs are the same expansion.
TEST(SweepManifest, SqliteManifestHoldsTheAxesAndReadsBackTheRuns) {
  SweepSpec s = grid_spec();
  s.samples = 3;
  s.seed = 9;
  s.vary.push_back(parse_vary("vehicle.mass=normal(400,20)"));
  s.compare = true;
  const Expansion e(s);
  const std::string text = manifest_json(s, "text", e, StoreKind::Sqlite);
  EXPECT_EQ(text.find("\"id\""), std::string::npos);  // no run list
  EXPECT_EQ(manifest_json(s, "text", e, StoreKind::Folders), manifest_json(s, "text", expand(s)));  // /1 as before
  const std::string dir = ::testing::TempDir() + "/tl-manifest-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/manifest.json") << text;
  const Manifest m = read_manifest(dir);
  EXPECT_EQ(m.store, StoreKind::Sqlite);
  ASSERT_EQ(m.size(), e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_EQ(m.run(i).id, e.at(i).id);
    EXPECT_EQ(m.run(i).values, e.at(i).values);
    EXPECT_EQ(m.run(i).seed, e.at(i).seed);
  }
}

}  // namespace
}  // namespace tl::sweep

// A sweep's worker parses the scenario text once and loads each run from a clone of
// the tree (ParsedScenario): every run must give what load_scenario_text gives, the
// same scenario (here: the same summary.json of a short run, expect locations
// included) or the same message with the same FILE:LINE:COL.
namespace tl {
namespace {

std::string text_of(const std::string& rel) {
  std::ifstream in(std::string(TL_SOURCE_DIR) + "/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string outcome(auto&& load) {
  try {
    const Scenario sc = load();
    std::string where;
    for (const auto& x : sc.expect) where += x.where + ";";
    Simulation sim(sc, nullptr);
    sim.run();
    return "ok " + where + "\n" + summary_json(sc, complete_result(sim), "p0");
  } catch (const ScenarioError& e) {
    return std::string("ScenarioError ") + e.what();
  } catch (const std::exception& e) {
    return std::string("error ") + e.what();
  }
}

void same(const std::string& text, const std::string& file, const std::vector<std::vector<Override>>& cases) {
  const ParsedScenario p(text, file);
  for (const auto& ov : cases) {
    std::string label;
    for (const auto& o : ov) label += o.path + "=" + o.value + " ";
    // Twice from the same parsed text: a load must leave the parsed tree as it was.
    const std::string want = outcome([&] { return load_scenario_text(text, file, ov); });
    EXPECT_EQ(outcome([&] { return p.load(ov); }), want) << label;
    EXPECT_EQ(outcome([&] { return p.load(ov); }), want) << label;
  }
}

TEST(SweepParsedScenario, EveryLoadEqualsALoadFromTheText) {
  const std::string file = "scenarios/paper/elhadri-braking.yaml";
  const std::string short_run = "1.0";
  std::vector<std::vector<Override>> cases = {
      {},
      {{"vehicle.mass", "372.25"}, {"road.mu", "0.41"}},
      {{"vehicle.mass", "-3"}},                          // a bad value: the --set message
      {{"road.muu", "0.4"}},                             // an unknown key
      {{"vehicle.mass", "[1, 2]"}},                      // a list where a number goes
      {{"road.mu", "0.5: x: ["}},                        // not YAML
      {{"controller.type", "none"}, {"expect", "{}"}},   // a sweep's arm off
      {{"expect.max_slip.max", "0.5"}},                  // into expect: from the text
      {{"expect.nosuch.min", "1"}},                      // a created node's message
      {{"sensors.wheel_speed.noise", "0.01"}},           // a map the override creates
      {{"controller.model_error", "0.5"}, {"sim.duration", "0.5"}},
  };
  for (auto& c : cases) c.push_back({"sim.duration", short_run});
  same(text_of(file), file, cases);
}

// A sweep's runs: the same override paths, new values each run (a worker writes them
// into the tree it kept from the run before). Interleaved with other lists of paths
// (an arm off), values of another shape, bad values and a value that is not YAML: each
// load must still equal the load from the text.
TEST(SweepParsedScenario, RunsAfterRunsReuseTheTreeExactly) {
  const std::string file = "scenarios/paper/elhadri-braking.yaml";
  const std::string text = text_of(file);
  std::vector<std::vector<Override>> cases;
  const char* masses[] = {"372.25", "401.5", "-3", "355", "[1, 2]", "449.875", "0.5: x: [", "412", "412", "1e2"};
  const char* mus[] = {"0.41", "0.8", "0.3", "[[0, 0.5], [1.0, 0.9]]", "0.55", "0.6", "0.35", "0.9", "0.9", "0.7"};
  for (int i = 0; i < 10; ++i) {
    cases.push_back({{"sim.duration", "0.6"}, {"vehicle.mass", masses[i]}, {"road.mu", mus[i]}});
    if (i % 3 == 1)  // the arm off of the same run
      cases.push_back({{"sim.duration", "0.6"}, {"vehicle.mass", masses[i]}, {"road.mu", mus[i]}, {"controller.type", "none"}, {"expect", "{}"}});
    if (i % 4 == 2)  // a key the text does not have (the override creates it), and sensors created
      cases.push_back({{"sim.duration", "0.6"}, {"controller.K", masses[i]}, {"sensors.wheel_speed.noise", mus[i]}});
  }
  same(text, file, cases);
  // Duplicate and nested paths: the last write wins, as apply_override's order gives.
  same(text, file,
       {{{"sim.duration", "0.6"}, {"road.mu", "0.3"}, {"road.mu", "0.5"}},
        {{"sim.duration", "0.6"}, {"road.mu", "0.4"}, {"road.mu", "0.7"}},
        {{"sim.duration", "0.6"}, {"sensors", "{wheel_speed: {noise: 0.01}}"}, {"sensors.wheel_speed.noise", "0.02"}},
        {{"sim.duration", "0.6"}, {"sensors", "{wheel_speed: {noise: 0.01}}"}, {"sensors.wheel_speed.noise", "0.03"}},
        {{"sim.duration", "0.6"}, {"sensors.wheel_speed.noise", "0.02"}, {"sensors", "{wheel_speed: {noise: 0.01}}"}},
        {{"sim.duration", "0.6"}, {"sensors.wheel_speed.noise", "0.05"}, {"sensors", "{wheel_speed: {noise: 0.01}}"}}});
}

// A sweep's check of a run that changes only numbers (known_valid, no load): it may
// say "valid" only where the load from the text succeeds, and where it says nothing
// the check loads the run (check_load), whose message is the text's. Runs after runs
// as a check worker sees them: numbers in and out of range, a value that is not a
// number, a choice, a value of another shape, keys of sections with a rule, and the
// rules across sections (wheel mass against mass, the control period against dt).
struct QuickCase {
  std::vector<Override> ov;
  bool quick;  // known_valid is expected to answer (true) or to leave it to the load
};

void check_like_a_worker(const std::string& text, const std::string& file, const std::vector<QuickCase>& cases) {
  const ParsedScenario p(text, file);
  for (const auto& c : cases) {
    std::string label;
    for (const auto& o : c.ov) label += o.path + "=" + o.value + " ";
    std::string want = "ok";
    try {
      (void)load_scenario_text(text, file, c.ov);
    } catch (const ScenarioError& e) {
      want = e.what();
    }
    const bool quick = p.known_valid(c.ov);
    EXPECT_EQ(quick, c.quick) << label;
    if (quick) {
      EXPECT_EQ(want, "ok") << label << ": known valid, but the load fails";
      continue;
    }
    std::string got = "ok";
    try {
      (void)p.check_load(c.ov);
    } catch (const ScenarioError& e) {
      got = e.what();
    }
    EXPECT_EQ(got, want) << label;
  }
}

TEST(SweepParsedScenario, KnownValidOnlyWhereTheLoadSucceeds) {
  const std::string file = "scenarios/paper/elhadri-braking.yaml";
  const std::string text = text_of(file);
  auto run = [](const char* mass, const char* mu) {
    return std::vector<Override>{{"sim.duration", "0.6"}, {"vehicle.mass", mass}, {"road.mu", mu}};
  };
  check_like_a_worker(text, file,
                      {{run("400", "0.5"), false},       // nothing checked yet: the load
                       {run("400", "0.5"), true},        // the same overrides
                       {run("372.25", "0.41"), true},    // new numbers, in range
                       {run("-3", "0.41"), false},       // out of range (> 0): the load's message
                       {run("0", "0.41"), false},        // the bound itself
                       {run("2e9", "0.41"), false},      // beyond 1e9
                       {run("abc", "0.41"), false},      // not a number
                       {run("[1, 2]", "0.41"), false},   // another shape
                       {run("1e2", "0.3"), true},        // after the bad ones: against the last good check
                       {run("410", "[[0, 0.5], [1.0, 0.9]]"), false},  // a schedule where a number was
                       {run("420", "0.5"), false},       // ... and a number again: loaded (the key was a list)
                       {run("430", "0.55"), true},
                       {run("430", "-0.2"), false},      // road.mu's check (a schedule's constant > 0)
                       {run("430", "1e-300"), true}});
  // A choice and a number where a choice goes; keys of sections with a rule (the
  // controller's and the tire's): always loaded.
  check_like_a_worker(text, file,
                      {{{{"sim.plant", "bullet"}, {"controller.K", "200"}, {"tire.B", "10"}}, false},
                       {{{"sim.plant", "reference"}, {"controller.K", "200"}, {"tire.B", "10"}}, false},
                       {{{"sim.plant", "3"}, {"controller.K", "200"}, {"tire.B", "10"}}, false},
                       {{{"sim.plant", "nosuch"}, {"controller.K", "200"}, {"tire.B", "10"}}, false},
                       {{{"sim.plant", "bullet"}, {"controller.K", "250"}, {"tire.B", "10"}}, false},
                       {{{"sim.plant", "bullet"}, {"controller.K", "-1"}, {"tire.B", "10"}}, false},
                       {{{"sim.plant", "bullet"}, {"controller.K", "200"}, {"tire.B", "12"}}, false}});
  // Rules across sections: the wheel mass must stay below the mass; the control period
  // and the delays whole steps of dt, dt at most 0.01 s, at most 1e9 steps.
  auto wm = [](const char* mass) {
    return std::vector<Override>{{"sim.duration", "0.6"}, {"vehicle.wheel_mass", "30"}, {"vehicle.mass", mass}};
  };
  check_like_a_worker(text, file,
                      {{wm("400"), false},
                       {wm("31"), true},
                       {wm("30"), false},    // the rule fails on the new numbers: the reference is dropped
                       {wm("25"), false},
                       {wm("350"), false},   // loaded (no reference), and kept
                       {wm("360"), true}});
  auto dt = [](const char* step, const char* duration) {
    return std::vector<Override>{{"sim.dt", step}, {"sim.duration", duration}};
  };
  check_like_a_worker(text, file,
                      {{dt("0.001", "0.6"), false},
                       {dt("0.0005", "0.6"), true},   // 2 steps a control period
                       {dt("0.001", "2e6"), false},   // 2e9 steps
                       {dt("0.001", "0.7"), false},   // loaded (the reference was dropped)
                       {dt("0.002", "0.7"), false},   // half a step a control period
                       {dt("0.001", "0.8"), false},
                       {dt("0.02", "0.8"), false},    // above 0.01 s
                       {dt("0.001", "0.9"), false},
                       {dt("0.001", "1.0"), true}});
}

// A sweep's run without a load (ParsedScenario::load after check_load): a worker checks its runs
// (check_load, known_valid), then runs them one after another; a run whose numbers
// alone changed is the reference's scenario with the new numbers and its derived
// values computed again. Each must give the same run as the load from the text
// (summary.json of a short run): keys that derive() reads (the mass into the law's
// model, the brake torque limit, the hydraulic gain, a table tire), the default wheel
// mass (0.1 of the mass), a friction schedule's constant, the step, sensors; a
// controller key (never patched), bad values in between (the load's message).
// `quick`: the check pass's known_valid() answered, so the run pass patches it.
void run_like_a_worker(const std::string& text, const std::string& file, const std::vector<QuickCase>& cases) {
  const ParsedScenario p(text, file);
  for (const auto& c : cases) {  // the check pass
    std::string label;
    for (const auto& o : c.ov) label += o.path + "=" + o.value + " ";
    const bool quick = p.known_valid(c.ov);
    EXPECT_EQ(quick, c.quick) << "check: " << label;
    if (!quick) {
      try {
        (void)p.check_load(c.ov);
      } catch (const ScenarioError&) {
      }
    }
  }
  for (const auto& c : cases) {  // the run pass, after the checks, as a worker runs
    std::string label;
    for (const auto& o : c.ov) label += o.path + "=" + o.value + " ";
    const std::string want = outcome([&] { return load_scenario_text(text, file, c.ov); });
    EXPECT_EQ(outcome([&] { return p.load(c.ov); }), want) << "run: " << label;
    if (c.quick) {
      EXPECT_EQ(want.substr(0, 3), "ok ") << "run: " << label;  // (a run, not two equal messages)
    }
  }
}

// The paper's text with another controller section.
std::string with_controller(const std::string& text, const std::string& section) {
  const std::size_t from = text.find("controller:\n"), to = text.find("sim:\n");
  return text.substr(0, from) + section + text.substr(to);
}

TEST(SweepParsedScenario, PatchedRunsEqualLoadsFromTheText) {
  const std::string paper = "scenarios/paper/elhadri-braking.yaml";
  auto run = [](const char* mass, const char* mu, const char* dt = "0.001") {
    return std::vector<Override>{{"sim.duration", "0.6"}, {"vehicle.mass", mass}, {"road.mu", mu}, {"sim.dt", dt}};
  };
  run_like_a_worker(text_of(paper), paper,
                    {{run("400", "0.5"), false},
                     {run("372.25", "0.41"), true},
                     {run("-3", "0.41"), false},  // bad: the load's message, in both passes
                     {run("449.875", "0.9"), true},
                     {run("449.875", "0.9", "0.0005"), true},
                     {run("355", "[[0, 0.5], [0.3, 0.9]]"), false},
                     {run("355", "0.3"), false},
                     {run("150", "0.3"), true},  // the default wheel mass 0.1 m: 15 kg
                     {run("420", "0.7"), true}});
  // The derived values of the baselines and the brakes: the torque limit and the
  // hydraulic modulator's gain (full torque / max_pressure) of the rule-based ABS.
  auto rb = [](const char* torque, const char* pressure, const char* mass) {
    return std::vector<Override>{{"sim.duration", "0.6"}, {"vehicle.max_brake_torque", torque},
                                 {"brakes.hydraulic.max_pressure", pressure}, {"vehicle.mass", mass}};
  };
  const std::string rb_text =
      with_controller(text_of(paper), "controller:\n  type: rule_based\n  slip_ref: 0.15\n  rate: 1000\nbrakes: {actuator: hydraulic}\n");
  run_like_a_worker(rb_text, paper,
                    {{rb("3000", "1.2e7", "400"), false},
                     {rb("2200", "1.2e7", "400"), true},
                     {rb("2200", "0.8e7", "380"), false},  // the brakes' section has a rule: loaded
                     {rb("4000", "0.8e7", "420"), true}});
  // A controller key (bang-bang's): checked alone, but never patched for a run.
  auto bb = [](const char* mass, const char* rate) {
    return std::vector<Override>{{"sim.duration", "0.6"}, {"vehicle.mass", mass}, {"controller.torque_rate", rate}};
  };
  const std::string bb_text =
      with_controller(text_of(paper), "controller:\n  type: bang_bang\n  slip_ref: 0.15\n  rate: 1000\n  torque_rate: 2e4\n");
  run_like_a_worker(bb_text, paper, {{bb("400", "2e4"), false}, {bb("380", "2e4"), true}, {bb("380", "3e4"), true}, {bb("390", "3e4"), true}});
  // --compare: the arm off (two more paths) between the runs, each list its own
  // reference in turn (the kept trees of both lists must stay as they were).
  auto arm = [](const char* mass, const char* mu, bool off) {
    std::vector<Override> o{{"sim.duration", "0.6"}, {"road.mu", mu}, {"vehicle.mass", mass}};
    if (off) o.push_back({"controller.type", "none"}), o.push_back({"expect", "{}"});
    return o;
  };
  run_like_a_worker(text_of(paper), paper,
                    {{arm("350", "0.3", true), false},
                     {arm("350", "0.3", false), false},
                     {arm("450", "0.3", true), false},
                     {arm("450", "0.3", false), false},
                     {arm("350", "0.6", true), false},
                     {arm("350", "0.6", false), false}});
  const std::string table = "scenarios/paper/elhadri-braking-table.yaml";
  run_like_a_worker(text_of(table), table,
                    {{{{"sim.duration", "0.6"}, {"vehicle.mass", "400"}}, false},
                     {{{"sim.duration", "0.6"}, {"vehicle.mass", "361"}}, true},
                     {{{"sim.duration", "0.7"}, {"vehicle.mass", "377"}}, true}});
  const std::string sensors = "scenarios/sensors/paper-48-teeth.yaml";
  auto sn = [](const char* noise, const char* mass) {
    return std::vector<Override>{{"sim.duration", "0.6"}, {"sensors.accel.noise", noise}, {"vehicle.mass", mass}};
  };
  run_like_a_worker(text_of(sensors), sensors, {{sn("0.05", "400"), false}, {sn("0.1", "390"), true}, {sn("0.02", "410"), true}});
}

TEST(SweepParsedScenario, CarsWithPresetsAndBadTextsToo) {
  const std::string car = "scenarios/car/straight-dry-abs.yaml";
  same(text_of(car), car,
       {{{"sim.duration", "0.3"}},
        {{"sim.duration", "0.3"}, {"vehicle.mass", "1400"}},
        {{"sim.duration", "0.3"}, {"tire.D", "-1"}},
        {{"sim.duration", "0.3"}, {"vehicle.preset", "nosuch"}}});
  // A base text that does not load: the message of the text, for every run.
  const std::string paper = text_of("scenarios/paper/elhadri-braking.yaml");
  std::string bad_value = paper;
  bad_value.replace(bad_value.find("sim:"), 4, "sim:\n  bogus: 1");
  same(bad_value, "bad.yaml", {{}, {{"road.mu", "0.3"}}});
  same("name: x\n  bad: [\n", "bad.yaml", {{}, {{"road.mu", "0.3"}}});
  same("", "empty.yaml", {{}});
  same("- a\n- b\n", "list.yaml", {{}});
  same("name: a\n---\nname: b\n", "two.yaml", {{}});
}

}  // namespace
}  // namespace tl
