// The chunked CSV writer writes what a per-value std::to_chars would, byte for byte.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include "tractionlab/io/format.hpp"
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

namespace tl {
namespace {

// io::shortest_chars is std::to_chars' text by another route (an exact 64.64 fixed-point
// search for the common doubles): compare them on values of every kind. (The wider
// comparison is tests/io/shortest_check.cpp, CTest io/shortest_check; its 575 million
// value run found no difference: docs/benchmarks.md.)
TEST(ShortestChars, WritesWhatToCharsWrites) {
  std::mt19937_64 rng(11);
  long checked = 0, differ = 0;
  auto check = [&](double v) {
    char a[32], b[io::kShortestRoom];
    const char* ea = std::to_chars(a, a + sizeof a, v).ptr;
    const char* eb = io::shortest_chars(b, v);
    ++checked;
    const std::string ta(a, static_cast<std::size_t>(ea - a)), tb(b, static_cast<std::size_t>(eb - b));
    if (ta != tb && ++differ <= 10) ADD_FAILURE() << ta << " written as " << tb;
  };
  for (int i = 0; i < 300000; ++i) {
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    check(v);  // any bit pattern: mostly the fallback
    const double u = std::ldexp(static_cast<double>(rng() >> 11) / 9007199254740992.0, static_cast<int>(rng() % 140) - 70);
    check(u);
    check(-u);
    // Short decimals and their neighbours (where the shortest form has few digits).
    const double w = static_cast<double>(rng() % 100000000) / std::pow(10.0, static_cast<double>(rng() % 20));
    check(w);
    check(std::nextafter(w, 1e300));
    check(std::nextafter(w, -1e300));
  }
  for (int e = -30; e < 30; ++e)
    for (int k = 1; k < 200; ++k) {
      check(k * std::pow(10.0, e));
      check(std::ldexp(static_cast<double>(k), e));
    }
  for (double v : {0.0, -0.0, 1e-5, 9.999999999999999e-6, 4503599627370495.5, 4503599627370496.0, 0.1, 0.3, 2.0 / 3.0,
                   1e21, 1e22, 123456789012345680.0, std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()})
    check(v);
  EXPECT_EQ(differ, 0) << "of " << checked;
}

}  // namespace
}  // namespace tl
