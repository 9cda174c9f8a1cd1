// Parameter sweeps: one scenario expanded into many runs (a grid, Monte Carlo
// samples, or both, optionally ABS on against off), run in parallel as
// processes, sliced into shards for a cluster, and merged into one sweep.csv.
//
// Folder layout of a sweep (OUT):
//   OUT/manifest.json          the whole sweep: scenario, axes, every run's id, seed and values
//                              (identical for every shard of the same sweep)
//   OUT/runs/<id>/summary.json a run that completed (any status: ok, expectation_failed, non_finite)
//   OUT/runs/<id>/timeseries.csv   only with --csv
//   OUT/runs/<id>/error.txt    a run that could not complete (exception, crash): its error
//   OUT/sweep.csv, OUT/plots/  written once every run of the manifest has a result in OUT
//                              (or by `tractionlab merge`)
//
// Run ids (README, "Sweeps"): p<i> for the i-th grid point (row-major, the first
// --grid slowest), s<j> for the j-th sample, joined by '-', then -on / -off with
// --compare; numbers zero-padded to max(4, digits) so that the ids sort in
// expansion order. A run's seed is the seed of its sample, splitmix64(S + j):
// every grid point and both arms see the same draws (common random numbers).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tractionlab/scenario/scenario.hpp"

namespace tl::sweep {

/// Bad sweep input (exit status 2): the message names the option and what was expected.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One --grid axis: a key and the YAML values it takes.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
  std::string spec;  ///< as given, for messages and the manifest
};

struct Distribution {
  enum class Kind { Uniform, Normal, Choice };
  Kind kind = Kind::Uniform;
  double a = 0.0;  ///< uniform: low; normal: mean
  double b = 0.0;  ///< uniform: high; normal: standard deviation
  std::vector<std::string> choices;  ///< choice: the YAML values, drawn with equal probability
  std::string spec;                  ///< as given
};

/// One --vary key with its distribution.
struct VaryAxis {
  std::string key;
  Distribution dist;
};

struct SweepSpec {
  std::string file;                 ///< the scenario file
  std::vector<Override> sets;       ///< --set, applied to every run before the varied keys
  std::vector<GridAxis> grid;
  long samples = -1;                ///< --samples N (-1: not given)
  std::uint64_t seed = 1;           ///< --seed S
  std::vector<VaryAxis> vary;
  bool compare = false;             ///< every point twice: as written (on) and controller.type none (off)
};

/// One run of the sweep.
struct RunSpec {
  std::string id;
  std::uint64_t seed = 0;  ///< the sample's seed (0 without --samples)
  std::vector<std::pair<std::string, std::string>> values;  ///< column -> YAML value (grid keys, vary keys, "arm")
  /// The overrides this run adds to the sweep's --set (arm off: controller.type=none, expect={}).
  std::vector<Override> overrides() const;
};

/// Parse "key=a:b:step" (inclusive range; values rounded to the decimals of the input)
/// or "key=v1,v2,..." (YAML values, commas inside [] or {} kept). Throws SweepError.
GridAxis parse_grid(const std::string& arg);
/// Parse "key=uniform(a,b)", "key=normal(m,s)" or "key=choice(v1,v2,...)". Throws SweepError.
VaryAxis parse_vary(const std::string& arg);

/// The values of an inclusive range a, a + step, ... <= b (1e-9 step tolerance),
/// computed as a + i step (no accumulation) and printed with `decimals` digits
/// after the point (-1: shortest round-trip form). Throws SweepError if empty.
std::vector<std::string> range_values(double a, double b, double step, int decimals);

/// The columns of sweep.csv that name a run's varied values: grid keys, vary keys, then "arm" with compare.
std::vector<std::string> columns(const SweepSpec& spec);

/// Every run, in expansion order (which is also id order). Throws SweepError on
/// bad combinations: zero samples, --vary without --samples, nothing to sweep, a key twice.
std::vector<RunSpec> expand(const SweepSpec& spec);

/// Load every run's scenario (strict validation) before anything runs; throws
/// SweepError naming the run id and the scenario error.
void validate(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs);

/// splitmix64 step (public for tests): advances state, returns the next number.
std::uint64_t splitmix64(std::uint64_t& state);
/// The seed of sample j of a sweep seeded with S.
std::uint64_t sample_seed(std::uint64_t S, long j);

/// A slice of the runs: index in [0, count).
struct Shard {
  long index = 0;
  long count = 1;
};
/// Parse "I/N" (0 <= I < N). Throws SweepError.
Shard parse_shard(const std::string& s);
/// From SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT (and SLURM_ARRAY_TASK_MIN, default 0), if set.
std::optional<Shard> shard_from_environment();
/// The runs of a shard: positions i of the sorted run list with i % count == index (round robin,
/// so that slow corners of a grid spread over the shards).
std::vector<std::size_t> shard_positions(std::size_t n_runs, const Shard& shard);

/// manifest.json: the same bytes for every shard of one sweep.
std::string manifest_json(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs);

struct ExecOptions {
  int jobs = 1;        ///< processes at once
  bool csv = false;    ///< keep each run's timeseries.csv
  /// Called after every finished run: done (this invocation), total (this invocation), failed so far, id.
  std::function<void(std::size_t done, std::size_t total, std::size_t failed, const std::string& id)> progress;
};

struct ExecReport {
  std::size_t skipped = 0;   ///< already complete (resume)
  std::size_t ran = 0;
  std::size_t failed = 0;    ///< ended without a summary (error.txt written)
};

/// Is OUT/runs/<id> complete (a summary.json)?
bool run_complete(const std::string& out, const std::string& id);

/// Run these runs (skipping complete ones) in up to jobs child processes (fork: Bullet's
/// profiler is global state, so runs never share a process). A child that throws or dies
/// leaves OUT/runs/<id>/error.txt; the others go on.
ExecReport execute(const SweepSpec& spec, const std::string& scenario_text, const std::vector<RunSpec>& runs,
                   const std::vector<std::size_t>& positions, const std::string& out, const ExecOptions& opt);

/// A sweep read back from OUT/manifest.json.
struct Manifest {
  std::string text;                 ///< the file's bytes
  std::vector<std::string> columns;
  std::vector<RunSpec> runs;        ///< sorted by id
  std::vector<std::string> grid_keys, vary_keys;
  bool compare = false;
};
Manifest read_manifest(const std::string& dir);

/// One row of sweep.csv: a run of the manifest and what its folder holds.
struct MergedRow {
  RunSpec run;
  std::string status;  ///< ok, expectation_failed, non_finite (summary.json); error (error.txt); missing
  std::string error;   ///< summary's message or error.txt, one line
  std::map<std::string, std::string> metrics;  ///< metric -> number as summary.json printed it ("" for null)
};

/// The runs of one manifest found in any of dirs (the first dir holding a run's result wins), sorted by id.
std::vector<MergedRow> collect(const Manifest& m, const std::vector<std::string>& dirs);

/// sweep.csv: id, seed, the varied columns, status, error, every metric of metric_names().
std::string sweep_csv(const Manifest& m, const std::vector<MergedRow>& rows);

/// gnuplot figures into plots_dir: for each metric a heatmap over the first two grid keys (on,
/// off and on - off side by side with compare), a line over a single grid key, and histograms
/// for Monte Carlo samples. Means over the other axes. Returns the written files (names in
/// plots_dir); throws io::IoError if gnuplot fails.
std::vector<std::string> write_sweep_plots(const Manifest& m, const std::vector<MergedRow>& rows,
                                           const std::string& plots_dir, const std::vector<std::string>& metrics);

}  // namespace tl::sweep
