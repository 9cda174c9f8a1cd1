#include "tractionlab/run/csv_writer.hpp"

#include <algorithm>
#include <cstring>

#include "tractionlab/io/format.hpp"

namespace tl {
namespace {

constexpr std::size_t kChunkBytes = 32 * 1024;  // of doubles: 215 rows of the quarter car's 19 columns
constexpr std::size_t kValueBytes = 25;          // of text a value: 24 characters and a separator

}  // namespace

CsvRowWriter::CsvRowWriter(std::ostream& out, std::size_t columns)
    : out_(out),
      columns_(columns),
      rows_per_chunk_(std::max<std::size_t>(1, kChunkBytes / (sizeof(double) * columns))),
      chunk_(rows_per_chunk_ * columns_),
      text_(new char[rows_per_chunk_ * columns_ * kValueBytes + sizeof(Cached::text)]),
      cache_(columns_) {
  // Every column starts as the text of +0.0 (bits 0), so the loop needs no "empty" test.
  for (Cached& c : cache_) c.len = static_cast<unsigned char>(io::shortest_chars(c.text, 0.0) - c.text);
}

void CsvRowWriter::flush() {
  // Many columns hold their value for many rows (the reference slip, the road's
  // friction, a held command, a phase flag): a value bitwise equal to the column's
  // last one reuses its text instead of being formatted again (~170 instructions).
  // Each number takes at most 24 characters (to_chars' longest double) and a
  // separator: the buffer (kValueBytes a value, and a text's size at the end) has room
  // for that, so the loop writes without checks, and copies 24 bytes of a text whatever
  // its length (one fixed-size copy; the bytes after it are overwritten by the next
  // value or not written out). Every value is followed by ','; a row's last by '\n'.
  static_assert(sizeof(Cached::text) >= io::kShortestRoom, "shortest_chars' room");
  static_assert(kValueBytes >= 24 + 1, "a value's longest text and its separator");
  char* const begin = text_.get();
  char* out = begin;
  const double* v = chunk_.data();
  Cached* const cache = cache_.data();
  for (std::size_t r = 0; r < filled_; ++r) {
    for (std::size_t k = 0; k < columns_; ++k, ++v) {
      Cached& last = cache[k];
      std::uint64_t bits;
      std::memcpy(&bits, v, sizeof bits);
      if (bits != last.bits) {
        // The shortest round-trip form, the same characters as std::to_chars (io/format.hpp).
        last.len = static_cast<unsigned char>(io::shortest_chars(last.text, *v) - last.text);
        last.bits = bits;
      }
      std::memcpy(out, last.text, 24);
      out += last.len;
      *out++ = ',';
    }
    out[-1] = '\n';
  }
  out_.write(begin, out - begin);
  filled_ = 0;
}

}  // namespace tl
