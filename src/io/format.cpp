#include "tractionlab/io/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <utility>

namespace tl::io {
namespace {

__extension__ typedef unsigned __int128 u128;

constexpr std::uint64_t kPow10[] = {1ULL,
                                    10ULL,
                                    100ULL,
                                    1000ULL,
                                    10000ULL,
                                    100000ULL,
                                    1000000ULL,
                                    10000000ULL,
                                    100000000ULL,
                                    1000000000ULL,
                                    10000000000ULL,
                                    100000000000ULL,
                                    1000000000000ULL,
                                    10000000000000ULL,
                                    100000000000000ULL,
                                    1000000000000000ULL,
                                    10000000000000000ULL,
                                    100000000000000000ULL,
                                    1000000000000000000ULL,
                                    10000000000000000000ULL};

// 5^f for f <= 27 (5^27 < 2^63).
constexpr std::uint64_t kPow5[] = {1ULL,
                                   5ULL,
                                   25ULL,
                                   125ULL,
                                   625ULL,
                                   3125ULL,
                                   15625ULL,
                                   78125ULL,
                                   390625ULL,
                                   1953125ULL,
                                   9765625ULL,
                                   48828125ULL,
                                   244140625ULL,
                                   1220703125ULL,
                                   6103515625ULL,
                                   30517578125ULL,
                                   152587890625ULL,
                                   762939453125ULL,
                                   3814697265625ULL,
                                   19073486328125ULL,
                                   95367431640625ULL,
                                   476837158203125ULL,
                                   2384185791015625ULL,
                                   11920928955078125ULL,
                                   59604644775390625ULL,
                                   298023223876953125ULL,
                                   1490116119384765625ULL,
                                   7450580596923828125ULL};

// The number of decimal digits of n > 0.
inline int decimal_digits(std::uint64_t n) {
  const int bits = 64 - __builtin_clzll(n);
  const int d = (bits * 1233) >> 12;  // floor(log10(2^bits)): n has d or d + 1 digits
  return d + (n >= kPow10[d] ? 1 : 0);
}

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The 8 ASCII digits of n < 10^8, zero-padded, most significant first, as the bytes of
// a word in memory order (stored with one 8-byte copy).
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
// P. Khuong's and D. Lemire's SWAR conversion: both halves of 4 digits at once (checked
// against printf("%08u") for every n < 10^8 when it was written).
inline std::uint64_t digits8(std::uint32_t n) {
  const std::uint64_t merged = (n / 10000) | (std::uint64_t(n % 10000) << 32);
  const std::uint64_t top = ((merged * 10486ULL) >> 20) & ((0x7FULL << 32) | 0x7FULL);  // / 100
  const std::uint64_t bot = merged - 100ULL * top;
  const std::uint64_t hundreds = (bot << 16) + top;
  std::uint64_t tens = (hundreds * 103ULL) >> 10;  // / 10
  tens &= (0xFULL << 48) | (0xFULL << 32) | (0xFULL << 16) | 0xFULL;
  tens += (hundreds - 10ULL * tens) << 8;
  return tens + 0x3030303030303030ULL;
}
#else
inline std::uint64_t digits8(std::uint32_t n) {
  char b[8];
  for (int i = 7; i >= 0; --i) {
    b[i] = static_cast<char>('0' + n % 10);
    n /= 10;
  }
  std::uint64_t w;
  std::memcpy(&w, b, 8);
  return w;
}
#endif

// The 17 digits of d < 10^17 (zero-padded on the left) to [p, p + 17), with fixed-size stores.
inline void write17(char* p, std::uint64_t d) {
  const std::uint64_t c0 = d / 10000000000000000ULL;
  const std::uint64_t r = d - c0 * 10000000000000000ULL;
  const std::uint64_t h = r / 100000000, l = r - h * 100000000;
  const std::uint64_t wh = digits8(static_cast<std::uint32_t>(h)), wl = digits8(static_cast<std::uint32_t>(l));
  p[0] = static_cast<char>('0' + c0);
  std::memcpy(p + 1, &wh, 8);
  std::memcpy(p + 9, &wl, 8);
}

}  // namespace

char* shortest_chars(char* first, double v) {
  // The shortest round-trip digits are those of the fewest decimal places at which an
  // integer N has N / 10^f inside the rounding interval of v = m 2^-s, whose ends are
  // (2m -+ 1) / 2^(s+1) (inclusive for even m: round-half-even reads them back to v);
  // of those the one nearest v, ties to even (Ryu's choice, which libstdc++'s to_chars
  // uses). For m not a power of two the interval is symmetric, so the nearest N is in
  // it whenever any N is.
  //
  // Exact integer arithmetic in 64.64 fixed point: V = v 10^f 2^64 and the half width
  // H = 10^f 2^(63-s), both integers, as m 5^f 2^(f+64-s) and 5^f 2^(f+63-s): for the
  // binary exponents taken here (2^-34 <= |v| < 2^52) f = 16 - k_est lies in [1, 27]
  // and f + 64 - s in [5, 64], so 5^f < 2^63, m 5^f < 2^116 and V < 2 10^17 2^64 < 2^122
  // (v 10^f < 2 10^17). The integer part of V +- H is the high word.
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const std::uint64_t frac = bits & ((1ULL << 52) - 1);
  const int bexp = static_cast<int>((bits >> 52) & 0x7ff);
  // Zero, subnormals, infinities and NaN, powers of two (asymmetric interval), |v| >= 2^52
  // (integers without a fraction bit), |v| < 2^-34: std::to_chars.
  if (static_cast<unsigned>(bexp - (1023 - 34)) > 34U + 51U || frac == 0) return std::to_chars(first, first + 24, v).ptr;
  const std::uint64_t m = frac | (1ULL << 52);
  const int be = bexp - 1023;  // 2^be <= |v| < 2^(be+1), -34 <= be <= 51
  // Decimal exponent: 10^k <= |v| < 10^(k+1) for k = k_est or k_est + 1, so f = 16 - k_est
  // decimal places give 17 or 18 significant digits, always enough to round-trip.
  const int k_est = (be * 78913) >> 18;  // floor(be log10(2)) for |be| < 1650
  const int f = 16 - k_est;
  const int sh = f + 12 + be;  // f + 64 - s with s = 52 - be
  const std::uint64_t p5 = kPow5[f];
  const u128 V = (u128(m) * p5) << sh;
  const u128 H = u128(p5) << (sh - 1);
  const u128 lo = V - H, hi = V + H;
  // The candidates at f places: [nlo, nhi] = [floor(lo) + 1, floor(hi)]. No end is an
  // integer, so whether the ends belong (even m) does not matter: (2m -+ 1) 10^f / 2^(s+1)
  // has an odd 2m -+ 1 and 10^f only f < s + 1 factors of 2 (53 - be > 16 - k_est for
  // be <= 51).
  std::uint64_t nlo = static_cast<std::uint64_t>(lo >> 64) + 1, nhi = static_cast<std::uint64_t>(hi >> 64);
  if (nlo > nhi) return std::to_chars(first, first + 24, v).ptr;  // not reached (17 digits always do)
  // Drop decimal places while a candidate is left: [ceil(lo / 10^j), floor(hi / 10^j)]
  // (nested ceilings and floors of divisions by 10 compose, so one place at a time is
  // the same as j at once).
  int j = 0;
  while (nhi / 10 >= (nlo + 9) / 10) {
    nhi /= 10;
    nlo = (nlo + 9) / 10;
    ++j;
  }
  std::uint64_t d;
  if (nlo == nhi) {
    d = nlo;  // the only candidate
  } else {
    // The nearest to v of several, ties to even: v 10^(f-j) = (q0 + fr / 2^64) / 10^j.
    const std::uint64_t q0 = static_cast<std::uint64_t>(V >> 64), fr = static_cast<std::uint64_t>(V);
    bool up, tie;
    if (j == 0) {
      d = q0;
      up = fr > (1ULL << 63);
      tie = fr == (1ULL << 63);
    } else {
      const std::uint64_t p10 = kPow10[j], h = p10 / 2;
      d = q0 / p10;
      const std::uint64_t r = q0 - d * p10;
      up = r > h || (r == h && fr != 0);
      tie = r == h && fr == 0;
    }
    if (up || (tie && (d & 1))) ++d;
  }
  // d lies in [nlo, nhi], which holds no multiple of 10 (else j would be larger): its
  // last digit is not 0, so d's n digits are the significant ones.
  const int n = decimal_digits(d);
  if (n > 17) return std::to_chars(first, first + 24, v).ptr;  // not reached (17 digits always do)
  const int e = j - f;      // v = d 10^e
  const int x = e + n - 1;  // scientific exponent, -11 <= x <= 15
  char* p = first;
  *p = '-';
  p += bits >> 63;
  // The n digits then zeros: the 17 digits of d 10^(17-n).
  const std::uint64_t d17 = d * kPow10[17 - n];
  // to_chars takes the fixed form where it is not longer than the scientific one, which
  // here (a two-digit exponent) is n + (n > 1) + 4 characters long.
  if (x >= 0) {
    if (e <= 4 + (n > 1 ? 1 : 0)) {
      if (e >= 0) {
        // An integer below 2^52, x + 1 <= 16 digits: d's, then the padding zeros.
        write17(p, d17);
        return p + x + 1;
      }
      // x + 1 digits, the point, -e digits: the tail moved up by one (16 bytes; n - x - 1 <= 16).
      write17(p, d17);
      char tail[16];
      std::memcpy(tail, p + x + 1, 16);
      p[x + 1] = '.';
      std::memcpy(p + x + 2, tail, 16);
      return p + n + 1;
    }
  } else if (x >= (n > 1 ? -4 : -3)) {
    // 0. then -x - 1 <= 3 zeros, then the n digits.
    std::memcpy(p, "0.000000", 8);
    write17(p + 1 - x, d17);
    return p + 1 - x + n;
  }
  write17(p + 1, d17);
  p[0] = p[1];
  p[1] = '.';
  p += n > 1 ? n + 1 : 1;
  const int ax = x < 0 ? -x : x;
  char ex[4] = {'e', x < 0 ? '-' : '+', kDigitPairs[2 * ax], kDigitPairs[2 * ax + 1]};
  std::memcpy(p, ex, 4);
  return p + 4;
}

std::string shortest(double v) {
  char buf[kShortestRoom];
  return std::string(buf, shortest_chars(buf, v));
}

std::string json_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "null";
  return shortest(*v);
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

std::string table_number(const std::optional<double>& v, int prec) {
  if (!v) return "null";
  std::ostringstream os;
  os << std::setprecision(prec) << *v;
  return os.str();
}

}  // namespace tl::io
