#include <png.h>
#include <zlib.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "tractionlab/render/renderer.hpp"

namespace tl::render {

namespace {
struct PngError {
  char message[256] = {0};
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(e->message, sizeof e->message, "%s", msg);
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

// Plain C control flow only between setjmp and the end: nothing here owns a C++
// object that a longjmp would skip destroying.
bool write_rows(std::FILE* fp, png_bytepp rows, int w, int h, int level, PngError* err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, on_png_error, on_png_warning);
  if (!png) {
    std::snprintf(err->message, sizeof err->message, "png_create_write_struct failed");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(err->message, sizeof err->message, "png_create_info_struct failed");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, fp);
  // Level 1 with no row filter is about 5x faster than libpng's defaults here and the
  // flat-shaded frames still compress well (see docs/rendering.md).
  png_set_compression_level(png, level);
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_filler(png, 0, PNG_FILLER_AFTER);  // input rows are RGBA: drop the alpha byte
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}
}  // namespace

void write_png(const std::string& path, const Image& img, int level) {
  if (img.width <= 0 || img.height <= 0 ||
      img.rgba.size() < static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4) {
    throw std::runtime_error("render: cannot write '" + path + "': empty or inconsistent image");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height));
  const std::size_t stride = static_cast<std::size_t>(img.width) * 4;
  // Image rows are bottom first; PNG wants the top row first.
  auto* data = const_cast<png_bytep>(img.rgba.data());
  for (int y = 0; y < img.height; ++y) {
    rows[static_cast<std::size_t>(y)] = data + static_cast<std::size_t>(img.height - 1 - y) * stride;
  }
  // Written as PATH.part, created with O_EXCL | O_NOFOLLOW (whatever is planted at that
  // name, a symlink included, is unlinked as a name and never followed or written
  // into), then renamed over PATH: a frame appears only when complete, and a symlink at
  // PATH is replaced, not followed. (Not fsync'd: a frame is not a result a reader
  // trusts after a power cut; the run's summary is.)
  const std::string part = path + ".part";
  ::unlink(part.c_str());
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("render: cannot create '" + part + "': " + std::strerror(errno));
  std::FILE* fp = ::fdopen(fd, "wb");
  if (!fp) {
    const int e = errno;
    ::close(fd);
    ::unlink(part.c_str());
    throw std::runtime_error("render: cannot open '" + part + "' for writing: " + std::strerror(e));
  }
  static thread_local std::vector<char> buffer(1 << 20);
  std::setvbuf(fp, buffer.data(), _IOFBF, buffer.size());
  PngError err;
  const bool ok = write_rows(fp, rows.data(), img.width, img.height, level, &err);
  const bool flushed = std::fflush(fp) == 0 && !std::ferror(fp);
  const int flush_errno = errno;
  const bool closed = std::fclose(fp) == 0;
  const int close_errno = errno;
  if (!ok || !flushed || !closed) {
    ::unlink(part.c_str());
    if (!ok) throw std::runtime_error("render: libpng failed writing '" + path + "': " + err.message);
    throw std::runtime_error("render: error writing '" + path + "': " + std::strerror(!flushed ? flush_errno : close_errno));
  }
  if (::rename(part.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(part.c_str());
    throw std::runtime_error("render: cannot rename '" + part + "' to '" + path + "': " + std::strerror(e));
  }
}

}  // namespace tl::render
