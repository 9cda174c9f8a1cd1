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
//
// One header per concern: sweep_spec.hpp (axes, expansion, seeds), sweep_shard.hpp,
// sweep_manifest.hpp, sweep_exec.hpp (worker processes), sweep_merge.hpp (sweep.csv),
// sweep_plots.hpp; this one includes them all.
#pragma once

#include "tractionlab/study/sweep_exec.hpp"
#include "tractionlab/study/sweep_manifest.hpp"
#include "tractionlab/study/sweep_merge.hpp"
#include "tractionlab/study/sweep_plots.hpp"
#include "tractionlab/study/sweep_shard.hpp"
#include "tractionlab/study/sweep_spec.hpp"
#include "tractionlab/study/sweep_store.hpp"
