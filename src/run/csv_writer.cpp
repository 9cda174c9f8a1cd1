#include "tractionlab/run/csv_writer.hpp"

#include <algorithm>
#include <cstring>

#include "tractionlab/io/format.hpp"

namespace tl {
namespace {

constexpr std::size_t kChunkBytes = 32 * 1024;  // of doubles: 215 rows of the quarter car's 19 columns

}  // namespace

CsvRowWriter::CsvRowWriter(std::ostream& out, std::size_t columns)
    : out_(out),
      columns_(columns),
      rows_per_chunk_(std::max<std::size_t>(1, kChunkBytes / (sizeof(double) * columns))),
      chunk_(rows_per_chunk_ * columns_),
      text_(new char[rows_per_chunk_ * columns_ * (sizeof(Cached::text) + 1)]),
      cache_(columns_) {}

void CsvRowWriter::flush() {
  // Many columns hold their value for many rows (the reference slip, the road's
  // friction, a held command, a phase flag): a value bitwise equal to the column's
  // last one reuses its text instead of being formatted again (~250 instructions).
  // Each number takes at most 24 characters (to_chars' longest double) and a
  // separator: the buffer (32 bytes a value) has room for that, so the loop writes
  // without checks, and copies 24 bytes of a text whatever its length (one fixed-size
  // copy; the bytes after it are overwritten by the next value or not written out).
  static_assert(sizeof(Cached::text) >= 24, "a text holds 24 characters");
  char* const begin = text_.get();
  char* out = begin;
  const double* v = chunk_.data();
  for (std::size_t r = 0; r < filled_; ++r) {
    for (std::size_t k = 0; k < columns_; ++k, ++v) {
      Cached& last = cache_[k];
      std::uint64_t bits;
      std::memcpy(&bits, v, sizeof bits);
      if (bits != last.bits || last.len == 0) {
        // The shortest round-trip form, the same characters as std::to_chars (io/format.hpp).
        last.len = static_cast<unsigned char>(io::shortest_chars(last.text, *v) - last.text);
        last.bits = bits;
      }
      std::memcpy(out, last.text, 24);
      out += last.len;
      *out++ = k + 1 < columns_ ? ',' : '\n';
    }
  }
  out_.write(begin, out - begin);
  filled_ = 0;
}

}  // namespace tl
