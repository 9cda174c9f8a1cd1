#include "tractionlab/run/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "tractionlab/io/error.hpp"

namespace fs = std::filesystem;

namespace tl {

OutputFolder::OutputFolder(const std::string& dir, const std::vector<std::string>& owned) : dir_(dir) {
  fs::create_directories(dir);
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    // A folder whose file system has no locks (EINVAL, ENOLCK) is written unlocked.
    if (e == EWOULDBLOCK)
      throw FolderBusy(dir + ": another tractionlab is writing this folder (it is locked until that run ends); "
                        "wait for it, or use another --out");
  }
  for (const auto& name : owned) {
    std::error_code ec;
    const bool folder = !name.empty() && name.back() == '/';
    const fs::path p = fs::path(dir) / (folder ? name.substr(0, name.size() - 1) : name);
    if (folder) fs::remove_all(p, ec);
    else if (!fs::is_directory(fs::symlink_status(p, ec))) fs::remove(p, ec);  // a folder at a file's name stays: the write names it
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw io::IoError("cannot remove " + p.string() + " (an earlier run's file): " + ec.message());
  }
}

OutputFolder::~OutputFolder() {
  if (fd_ >= 0) ::close(fd_);
}

void OutputFolder::discard(const std::vector<std::string>& names) const noexcept {
  for (const auto& name : names) {
    std::error_code ec;
    fs::remove(fs::path(dir_) / name, ec);
  }
}

}  // namespace tl
