// An output folder: one run's files, written as a set (README "Files appear only
// when complete", docs/output-folders.md).
//
//  - locked while written: flock(LOCK_EX) on the folder itself (no lock file among
//    the outputs); a second writer is refused with FolderBusy (exit 4) naming it;
//  - cleaned before anything is written: the files an earlier run left that this
//    run owns are removed, the commit marker first, so no file of that run is ever
//    presented beside this run's;
//  - committed by its marker, written last (a run's summary.json, a comparison's
//    comparison.json): a folder without its marker is incomplete, whatever else
//    it holds.
#pragma once

#include <string>
#include <vector>

#include "tractionlab/io/error.hpp"

namespace tl {

/// The folder is locked by another writer (exit 4, like any output that cannot be written).
class FolderBusy : public io::IoError {
 public:
  using io::IoError::IoError;
};

class OutputFolder {
 public:
  /// Creates DIR (std::filesystem errors as they are), locks it, then removes
  /// `owned` (names inside DIR, the marker first; "NAME/" is a folder, removed with
  /// its contents; a folder found at a file's name is left for the write to name).
  /// Throws io::IoError.
  OutputFolder(const std::string& dir, const std::vector<std::string>& owned);
  ~OutputFolder();  ///< unlocks
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::string& dir() const { return dir_; }
  /// Remove these names inside DIR, ignoring errors (a failed run rolling back).
  void discard(const std::vector<std::string>& names) const noexcept;

 private:
  std::string dir_;
  int fd_ = -1;
};

}  // namespace tl
