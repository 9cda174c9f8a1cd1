// io::shortest_chars against std::to_chars(double), its contract, on random bit patterns
// and on the classes of doubles where a shortest-digit search goes wrong if it is going to:
//
//   tl_shortest_check [N] [SEED]
//
// N (default 2,000,000) random values of each random class; the edge classes are fixed.
// Exit status 0 when every text is the same and no byte at or past 34 of the destination
// was written (the room io::kShortestRoom promises), 1 otherwise (the first 20 differences
// printed). CTest runs a small N; docs/benchmarks.md gives the big run's N and time.
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "tractionlab/io/format.hpp"

namespace {

long checked = 0, differ = 0;
constexpr int kWritten = 34;  // shortest_chars writes at most first[0, 34)

double from_bits(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}
std::uint64_t to_bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

void check(double v) {
  char a[32];
  char b[64];
  std::memset(b + kWritten, 0x5a, sizeof b - kWritten);
  const char* ea = std::to_chars(a, a + sizeof a, v).ptr;
  const char* eb = tl::io::shortest_chars(b, v);
  ++checked;
  bool bad = (ea - a) != (eb - b) || std::memcmp(a, b, static_cast<std::size_t>(ea - a)) != 0;
  for (std::size_t i = kWritten; i < sizeof b; ++i) bad = bad || b[i] != 0x5a;
  if (bad && ++differ <= 20)
    std::printf("%016" PRIx64 ": to_chars %s, shortest_chars %s\n", to_bits(v),
                std::string(a, static_cast<std::size_t>(ea - a)).c_str(),
                std::string(b, eb > b && eb - b <= 40 ? static_cast<std::size_t>(eb - b) : 0).c_str());
}
void check_pm(double v) {
  check(v);
  check(-v);
}
// v and its neighbours up to k ulps each way.
void around(double v, int k) {
  check_pm(v);
  double up = v, down = v;
  for (int i = 0; i < k; ++i) {
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, 0.0);
    check_pm(up);
    check_pm(down);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 2000000;
  std::mt19937_64 rng(argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 11);
  long classes[8] = {};
  // 0. The digit writer on every 8-digit group in both halves (against printf).
  {
    long bad = 0;
    const long step = n >= 2000000 ? 1 : 997;  // every group on a big run, every 997th on a small one
    for (long g = 0; g < 100000000; g += step) {
      const auto h = static_cast<std::uint64_t>(g), l = static_cast<std::uint64_t>(99999999 - g);
      char out[16], ref[24];
      tl::io::detail::digits16_for_test(out, h, l);
      std::snprintf(ref, sizeof ref, "%08" PRIu64 "%08" PRIu64, h, l);
      if (std::memcmp(out, ref, 16) != 0 && ++bad <= 5) std::printf("digits16(%s) wrote %.16s\n", ref, out);
    }
    if (bad) ++differ;
  }
  // 1. Any bit pattern (mostly huge or tiny exponents: the to_chars fallback).
  for (long i = 0; i < n; ++i) check(from_bits(rng()));
  classes[0] = checked;
  // 2. Random mantissa and sign, binary exponent in the fast path's range and a little
  //    beyond (2^-40 .. 2^56).
  for (long i = 0; i < n; ++i) {
    const std::uint64_t bexp = 1023 - 40 + rng() % 97;
    check(from_bits((rng() & 0x800FFFFFFFFFFFFFULL) | (bexp << 52)));
  }
  classes[1] = checked - classes[0];
  // 3. Round-half cases: v = odd 2^-t with t fraction bits is a half-integer at t - 1
  //    decimal places (v 10^(t-1) = odd 5^(t-1) / 2); where the ulp 2^-s exceeds
  //    10^-(t-1) (t - 1 > s / log2(10)) two candidates at t - 1 places tie, the choice
  //    to_chars makes (even) is tested. s = 52 - be fraction bits, be = 0 .. 51.
  for (long i = 0; i < n; ++i) {
    const int be = static_cast<int>(rng() % 52);
    const int s = 52 - be;
    const int t = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(s));  // 1 .. s fraction bits
    std::uint64_t m = (1ULL << 52) | (rng() & ((1ULL << 52) - 1));
    m &= ~((1ULL << (s - t)) - 1);
    m |= 1ULL << (s - t);  // the lowest set bit: exactly t fraction bits
    check_pm(std::ldexp(static_cast<double>(m), -s));
  }
  classes[2] = checked - classes[0] - classes[1];
  // 4. Decimals of 1 .. 17 significant digits (correctly rounded by strtod) at every
  //    decimal exponent 10^-25 .. 10^20, and their neighbours.
  for (long i = 0; i < n / 8; ++i) {
    const int digits = 1 + static_cast<int>(rng() % 17);
    std::uint64_t lead = 1 + rng() % 9;
    std::string s = std::to_string(lead);
    for (int k = 1; k < digits; ++k) s += static_cast<char>('0' + rng() % 10);
    const int e10 = static_cast<int>(rng() % 46) - 25;
    s += "e" + std::to_string(e10);
    around(std::strtod(s.c_str(), nullptr), 1);
  }
  // 5. 1e-5 .. 1e-7 and the fast path's lower end 2^-34 (5.8e-11) uniformly in log.
  for (long i = 0; i < n / 4; ++i) {
    check_pm(std::pow(10.0, -5.0 - 2.0 * static_cast<double>(rng() >> 11) / 9007199254740992.0));
    check_pm(std::ldexp(1.0 + static_cast<double>(rng() >> 11) / 9007199254740992.0, -35 + static_cast<int>(rng() % 3)));
  }
  classes[3] = checked - classes[0] - classes[1] - classes[2];
  // 6. Fixed edge classes: subnormals, every power of two, the integers near 2^52 and
  //    2^53, the neighbours of every 10^k and 5 10^k, the ends of the fast path.
  for (int k = 0; k < 2000; ++k) {
    check_pm(from_bits(static_cast<std::uint64_t>(k)));            // the smallest subnormals
    check_pm(from_bits((1ULL << 52) - 1 - static_cast<std::uint64_t>(k)));  // the largest
    check_pm(from_bits(rng() & ((1ULL << 52) - 1)));              // any
  }
  for (int e = -1074; e <= 1023; ++e) around(std::ldexp(1.0, e), 3);
  for (int k = -1000; k <= 1000; ++k) {
    check_pm(4503599627370496.0 + k);
    check_pm(9007199254740992.0 + 2.0 * k);
    check_pm(4503599627370496.0 + k + 0.5);
    check_pm(2251799813685248.0 + 0.25 * k);
  }
  for (int e = -325; e <= 308; ++e) {
    around(std::strtod(("1e" + std::to_string(e)).c_str(), nullptr), 40);
    around(std::strtod(("5e" + std::to_string(e)).c_str(), nullptr), 5);
    around(std::strtod(("9.9999999999999999e" + std::to_string(e)).c_str(), nullptr), 5);
  }
  for (double v : {0.0, 1e-5, 9.999999999999999e-6, 1e-4, 1e-3, 0.1, 0.3, 2.0 / 3.0, 1e15, 1e16, 123456789012345680.0,
                   std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::epsilon()})
    around(v, 3);
  classes[4] = checked - classes[0] - classes[1] - classes[2] - classes[3];
  std::printf(
      "%ld values (%ld any bits, %ld fast-path exponents, %ld round-half, %ld decimals and 1e-5..1e-7, %ld edges): %ld "
      "differ\n",
      checked, classes[0], classes[1], classes[2], classes[3], classes[4], differ);
  return differ == 0 ? 0 : 1;
}
