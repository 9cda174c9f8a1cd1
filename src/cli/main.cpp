// tractionlab: run a scenario, compare it against no controller, sweep it.
//   tractionlab run FILE [--out DIR] [--set key.path=value ...] [--no-csv] [--quiet]
//   tractionlab compare FILE [--out DIR] [--set ...] [--no-plots] [--quiet]
//   tractionlab check FILE [--set ...]
//   tractionlab sweep FILE ... / tractionlab merge DIR...
// Exit status: exit_codes.hpp (0 ok, 1 expectation failed, 2 bad input,
// 3 non-finite state, 4 I/O failure, 5 internal error).
#include <cstring>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "tractionlab/scenario/registry.hpp"
#include "exit_codes.hpp"

namespace tl::cli {

namespace {
const char* const kUsageText =
    "usage:\n"
    "  tractionlab run FILE [--out DIR] [--set key.path=value ...] [--no-csv] [--quiet] [--frames DIR] [--video FILE.mp4]\n"
    "  tractionlab compare FILE [--out DIR] [--set ...] [--controllers a,b,...] [--no-plots] [--quiet]\n"
    "                      [--frames DIR] [--video FILE.mp4]\n"
    "  tractionlab check FILE [--set key.path=value ...]\n"
    "  tractionlab sweep FILE [--out DIR] [--grid key=a:b:step|key=v1,v2,...]... [--samples N --seed S\n"
    "                    --vary key=uniform(a,b)|normal(m,s)|choice(v1,...)]... [--set ...] [--compare]\n"
    "                    [-j N] [--shard I/N] [--csv] [--metric NAME]... [--no-plots] [--quiet] [--dry-run]\n"
    "  tractionlab merge DIR... [--out DIR] [--metric NAME]... [--no-plots]\n"
    "  tractionlab schema [--markdown | --json | --metrics]\n"
    "  tractionlab tire FILE.tir|FILE.yaml [--set ...] [--points IN.csv --out OUT.csv] [--plot DIR]\n"
    "run:     DIR/timeseries.csv, DIR/summary.json (default DIR: results/<scenario name>)\n"
    "compare: DIR/on/, DIR/off/ (controller.type: none), DIR/comparison.json, DIR/comparison.md, DIR/plots/*.png;\n"
    "         with --controllers ({controllers}): DIR/<controller>/ each\n"
    "frames:  PNG frames (--frames DIR) or an mp4 (--video, needs ffmpeg); compare renders the runs side by side;\n"
    "         a render: section in the scenario sets size, fps, camera, HUD and writes DIR/frames by default\n"
    "check:   validate the scenario only\n"
    "sweep:   DIR/manifest.json, DIR/runs/<id>/, DIR/sweep.csv, DIR/plots/ (README, Sweeps)\n"
    "merge:   shards' DIR... into one sweep.csv and plots\n"
    "tire:    a tire alone (a .tir, or a scenario's tire: section): --points evaluates CSV rows (fz, kappa, alpha,\n"
    "         gamma, vx, pressure, mu; ISO-W) into Fx, Fy, Mz, Mx, My, mux, muy, Kxk, Kya, Rl; --plot writes DIR/*.csv,\n"
    "         DIR/*.png (gnuplot) and DIR/tire.md (docs/tire-mf61.md)\n"
    "schema:  every scenario key (unit, default, range, meaning) as Markdown tables or a JSON Schema; the metrics\n"
    "exit status: 0 all expectations hold, 1 an expectation fails, 2 bad input, 3 non-finite state,\n"
    "             4 I/O failure (an output cannot be written: --out, disk full, stdout, gnuplot), 5 internal error\n"
    "             (sweep: 1 a run failed without a summary; merge: 1 runs are missing)\n";

}  // namespace

std::string usage() {
  std::string u = kUsageText;
  const std::string key = "{controllers}";
  u.replace(u.find(key), key.size(), controller_list());
  return u;
}

namespace {

int dispatch(int argc, char** argv) {
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::cout << usage();
    return kExitOk;
  }
  if (argc >= 2 && std::strcmp(argv[1], "sweep") == 0) return sweep_main(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "merge") == 0) return merge_main(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "schema") == 0) return schema_main(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "tire") == 0) return tire_main(argc, argv);
  return run_main(argc, argv);
}

}  // namespace
}  // namespace tl::cli

int main(int argc, char** argv) {
  int rc = tl::cli::kExitInternal;
  try {
    rc = tl::cli::dispatch(argc, argv);
  } catch (...) {  // whatever a command did not handle: mapped to the table, never a crash
    rc = tl::cli::report_exception("tractionlab: ");
  }
  return tl::cli::check_stdout(rc);
}
