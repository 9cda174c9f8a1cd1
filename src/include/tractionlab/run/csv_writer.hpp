// The time-series writer: rows of doubles, each written in the shortest form that
// reads back to the same double (std::to_chars), comma separated, one row a line.
//
// Formatting is most of a row's cost (~170 instructions a new value with io::shortest_chars,
// ~550 with std::to_chars, ~20 a value for the loop and its copies; a row of the quarter
// car's 19 columns, about 12 of them new, costs about one physics tick of the quarter car). The simulation fills rows of
// a chunk with plain stores; a full chunk is formatted in one pass and written to
// the stream with one call. A value bitwise equal to its column's last one reuses
// that text. (A writer thread was tried and measured: on this 2-core machine it
// cost 50 % more CPU for no gain in wall time; docs/benchmarks.md.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace tl {

class CsvRowWriter {
 public:
  /// Rows of `columns` doubles to `out`.
  CsvRowWriter(std::ostream& out, std::size_t columns);
  ~CsvRowWriter() { finish(); }
  CsvRowWriter(const CsvRowWriter&) = delete;
  CsvRowWriter& operator=(const CsvRowWriter&) = delete;

  /// Storage for the next row: `columns` doubles to fill, then commit().
  double* row() { return chunk_.data() + filled_ * columns_; }
  void commit() {
    if (++filled_ == rows_per_chunk_) flush();
  }
  /// Write every committed row to the stream.
  void finish() {
    if (filled_) flush();
  }

 private:
  void flush();

  std::ostream& out_;
  std::size_t columns_;
  std::size_t rows_per_chunk_;
  std::vector<double> chunk_;
  std::size_t filled_ = 0;
  std::unique_ptr<char[]> text_;  // a chunk's text: 25 bytes a value (not zero-filled)
  struct Cached {  // a column's last value and its text (text: io::kShortestRoom bytes of room)
    std::uint64_t bits = 0;
    unsigned char len = 0;
    char text[47];
  };
  std::vector<Cached> cache_;
};

}  // namespace tl
