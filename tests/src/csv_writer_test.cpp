// The chunked CSV writer writes what a per-value std::to_chars would, byte for byte.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "tractionlab/run/csv_writer.hpp"

namespace tl {
namespace {

std::string reference(const std::vector<std::vector<double>>& rows) {
  std::string out;
  char buf[32];
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (k) out += ',';
      out.append(buf, std::to_chars(buf, buf + sizeof buf, r[k]).ptr);
    }
    out += '\n';
  }
  return out;
}

TEST(CsvRowWriter, WritesWhatToCharsWritesAcrossChunksAndRepeats) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  const double specials[] = {0.0, -0.0, 1.0, 0.15, 1e-300, 5e-324, -2.220446049250313e-16,
                             std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()};
  for (std::size_t columns : {1u, 3u, 19u, 64u}) {
    std::vector<std::vector<double>> rows;
    // Enough rows for several chunks, and not a whole number of them.
    for (int i = 0; i < 2777; ++i) {
      std::vector<double> r(columns);
      for (std::size_t k = 0; k < columns; ++k) {
        const int pick = static_cast<int>(rng() % 4);
        if (pick == 0 && i > 0) r[k] = rows.back()[k];                      // held value (the cache)
        else if (pick == 1) r[k] = specials[rng() % std::size(specials)];  // -0 after 0 must not reuse "0"
        else r[k] = u(rng);
      }
      rows.push_back(r);
    }
    std::ostringstream out;
    {
      CsvRowWriter w(out, columns);
      for (const auto& r : rows) {
        std::copy(r.begin(), r.end(), w.row());
        w.commit();
      }
      w.finish();
      w.finish();  // idempotent
    }
    EXPECT_EQ(out.str(), reference(rows)) << columns << " columns";
  }
}

TEST(CsvRowWriter, DestructorWritesWhatWasCommitted) {
  std::ostringstream out;
  {
    CsvRowWriter w(out, 2);
    w.row()[0] = 1.5;
    w.row()[1] = -2.0;
    w.commit();
  }
  EXPECT_EQ(out.str(), "1.5,-2\n");
}

}  // namespace
}  // namespace tl
