// Files that appear only when complete: written to a temporary file in the same
// folder, checked, flushed to the disk, then renamed over the target.
//
// The temporary file is created with O_CREAT | O_EXCL | O_NOFOLLOW: whatever is
// at its name (a symlink planted there, a file left by a killed run) is never
// followed or written into. A single writer's PATH.part is unlinked first (the
// link itself, not what it points to); shared files get a name unique to the
// writer. Every write is checked (short writes, a full disk); failures throw
// IoError naming the file.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <string_view>

#include "tractionlab/io/error.hpp"

namespace tl::io {

enum class Writers {
  One,     ///< one process writes PATH (a run's folder): the temporary file is PATH.part
  Shared,  ///< several may write PATH at once (a sweep's shards): PATH.part.<unique>
};

/// Write all of [data, data + n) to fd (retrying short writes and EINTR); false
/// with errno set on failure.
bool write_all(int fd, const void* data, std::size_t n);

/// Write a whole file atomically. Throws IoError.
void write_file_atomic(const std::string& path, std::string_view content, Writers writers = Writers::One);

/// A file written as it runs under PATH.part, renamed to PATH by commit();
/// removed if destroyed uncommitted (so a crash leaves no file looking complete).
class PendingFile {
 public:
  explicit PendingFile(std::string path, Writers writers = Writers::One);
  ~PendingFile();
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  std::ostream& stream();
  /// Flush, check every write, fsync, rename. Throws IoError.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tl::io
