#include "tractionlab/run/dir_run.hpp"

#include <filesystem>

#include "tractionlab/run/summary.hpp"

namespace fs = std::filesystem;

namespace tl {

DirRun::DirRun(const Scenario& sc, const std::string& dir, bool csv) : dir_(dir) {
  fs::create_directories(dir);
  if (csv) file_ = std::make_unique<io::PendingFile>((fs::path(dir) / "timeseries.csv").string());
  sim_ = std::make_unique<Simulation>(sc, file_ ? &file_->stream() : nullptr);
}

void DirRun::finish(const RunResult& result) {
  sim_->finish_output();
  if (file_) file_->commit();
  io::write_file_atomic((fs::path(dir_) / "summary.json").string(), summary_json(sim_->scenario(), result));
}

}  // namespace tl
