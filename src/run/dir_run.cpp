#include "tractionlab/run/dir_run.hpp"

#include <filesystem>

#include "tractionlab/run/summary.hpp"

namespace fs = std::filesystem;

namespace tl {

const std::vector<std::string>& DirRun::owned_files() {
  static const std::vector<std::string> names = {"summary.json", "timeseries.csv", "summary.json.part",
                                                 "timeseries.csv.part", "error.txt"};
  return names;
}

DirRun::DirRun(const Scenario& sc, const std::string& dir, bool csv, const std::string& run_id)
    : dir_(dir), run_id_(run_id), folder_(dir, owned_files()) {
  if (csv) file_ = std::make_unique<io::PendingFile>((fs::path(dir) / "timeseries.csv").string());
  sim_ = std::make_unique<Simulation>(sc, file_ ? &file_->stream() : nullptr);
}

void DirRun::finish(const RunResult& result) {
  sim_->finish_output();
  if (file_) file_->commit();
  try {
    io::write_file_atomic((fs::path(dir_) / "summary.json").string(), summary_json(sim_->scenario(), result, run_id_));
  } catch (...) {
    folder_.discard({"timeseries.csv"});  // no result without its marker
    throw;
  }
}

}  // namespace tl
