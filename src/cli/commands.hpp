// The commands of tractionlab, each `int NAME_main(argc, argv)` returning its
// exit status (exit_codes.hpp); main.cpp dispatches on argv[1].
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tractionlab/study/sweep_merge.hpp"

namespace tl::cli {

/// The usage text (main.cpp).
/// The usage text (the controllers' and plants' names from the registry).
std::string usage();

/// run, compare and check (run_commands.cpp).
int run_main(int argc, char** argv);
/// sweep (sweep_command.cpp).
int sweep_main(int argc, char** argv);
/// merge (merge_command.cpp).
int merge_main(int argc, char** argv);
int schema_main(int argc, char** argv);  // schema_cmd.cpp
int tire_main(int argc, char** argv);    // tire_cmd.cpp

/// OUT/sweep.csv and, with plots, OUT/plots/ for the --metric names; used by
/// sweep once all runs are in, and by merge (merge_command.cpp).
/// Returns the counts of sweep.csv's rows.
sweep::SweepCounts write_sweep_outputs(const sweep::Manifest& m, sweep::RowSource& rows, const std::filesystem::path& out, bool plots, const std::vector<std::string>& metrics,
                         bool quiet);

}  // namespace tl::cli
