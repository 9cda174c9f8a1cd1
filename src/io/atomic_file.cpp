#include "tractionlab/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <streambuf>
#include <system_error>
#include <vector>

namespace fs = std::filesystem;

namespace tl::io {

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) return false;
    if (w == 0) {  // no progress and no error: treat as a full device
      errno = ENOSPC;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

namespace {

// The temporary file of one atomic write: created exclusively beside the target,
// renamed over it by commit(), removed by the destructor otherwise.
class TempFile {
 public:
  TempFile(std::string path, Writers writers) : path_(std::move(path)) {
    constexpr int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
    if (writers == Writers::One) {
      tmp_ = path_ + ".part";
      ::unlink(tmp_.c_str());  // a leftover (or a planted link): the name, never its target
      fd_ = ::open(tmp_.c_str(), flags, 0666);
    } else {
      std::random_device rd;
      for (int attempt = 0; attempt < 16; ++attempt) {
        char suffix[24];
        std::snprintf(suffix, sizeof suffix, ".part.%08x%04x", static_cast<unsigned>(rd()), static_cast<unsigned>(rd() & 0xffff));
        tmp_ = path_ + suffix;
        fd_ = ::open(tmp_.c_str(), flags, 0666);
        if (fd_ >= 0 || errno != EEXIST) break;
      }
    }
    if (fd_ < 0) throw IoError("cannot write " + tmp_);
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(tmp_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  int fd() const { return fd_; }
  const std::string& tmp() const { return tmp_; }
  [[noreturn]] void fail_write() const { throw IoError("error writing " + tmp_); }

  void write(const void* data, std::size_t n) {
    if (!write_all(fd_, data, n)) fail_write();
  }

  // The data on the disk before the name appears (a complete-looking file after a
  // power cut must be complete), then the rename.
  void commit() {
    if (::fsync(fd_) != 0 && errno != EINVAL) fail_write();  // EINVAL: a file that cannot be synced
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0 && errno != EINTR) fail_write();
    std::error_code ec;
    fs::rename(tmp_, path_, ec);
    if (ec) throw IoError(fs::filesystem_error("cannot rename", tmp_, path_, ec).what());
    committed_ = true;
  }

 private:
  std::string path_, tmp_;
  int fd_ = -1;
  bool committed_ = false;
};

// A stream buffer over the temporary file's descriptor that remembers the first
// failed write (the stream goes bad; commit() reports it).
class FdBuf final : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }
  bool failed() const { return failed_; }
  bool drain() { return flush_buffer(); }

 protected:
  int_type overflow(int_type c) override {
    if (!flush_buffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flush_buffer() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const auto count = static_cast<std::size_t>(n);
    if (count > static_cast<std::size_t>(epptr() - pptr())) {
      if (!flush_buffer()) return 0;
      if (count >= buf_.size()) {  // a big block goes straight to the file
        if (!write_all(fd_, s, count)) {
          failed_ = true;
          return 0;
        }
        return n;
      }
    }
    std::memcpy(pptr(), s, count);
    pbump(static_cast<int>(count));
    return n;
  }

 private:
  bool flush_buffer() {
    if (failed_) return false;
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    if (n && !write_all(fd_, pbase(), n)) failed_ = true;
    setp(buf_.data(), buf_.data() + buf_.size());
    return !failed_;
  }

  int fd_;
  std::vector<char> buf_;
  bool failed_ = false;
};

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content, Writers writers) {
  TempFile f(path, writers);
  f.write(content.data(), content.size());
  f.commit();
}

struct PendingFile::Impl {
  TempFile file;
  FdBuf buf;
  std::ostream out;
  Impl(std::string path, Writers writers) : file(std::move(path), writers), buf(file.fd()), out(&buf) {}
};

PendingFile::PendingFile(std::string path, Writers writers) : impl_(std::make_unique<Impl>(std::move(path), writers)) {}

PendingFile::~PendingFile() = default;

std::ostream& PendingFile::stream() { return impl_->out; }

void PendingFile::commit() {
  impl_->out.flush();
  if (!impl_->out || !impl_->buf.drain() || impl_->buf.failed()) impl_->file.fail_write();
  impl_->file.commit();
}

}  // namespace tl::io
