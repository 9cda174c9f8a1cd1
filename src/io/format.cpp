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


// The number of decimal digits of n > 0.
int decimal_digits(std::uint64_t n) {
  const int bits = 64 - __builtin_clzll(n);
  const int d = (bits * 1233) >> 12;  // floor(log10(2^bits)): n has d or d + 1 digits
  return d + (n >= kPow10[d] ? 1 : 0);
}

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
// The 8 ASCII digits of n < 10^8, zero-padded, in memory order of a little-endian word
// (P. Khuong's and D. Lemire's SWAR conversion: both halves of 4 digits at once; checked
// against printf("%08u") for every n < 10^8 when it was written).
std::uint64_t digits8(std::uint32_t n) {
  const std::uint64_t merged = (n / 10000) | (std::uint64_t(n % 10000) << 32);
  const std::uint64_t top = ((merged * 10486ULL) >> 20) & ((0x7FULL << 32) | 0x7FULL);  // / 100
  const std::uint64_t bot = merged - 100ULL * top;
  const std::uint64_t hundreds = (bot << 16) + top;
  std::uint64_t tens = (hundreds * 103ULL) >> 10;  // / 10
  tens &= (0xFULL << 48) | (0xFULL << 32) | (0xFULL << 16) | 0xFULL;
  tens += (hundreds - 10ULL * tens) << 8;
  return tens + 0x3030303030303030ULL;
}

// The n decimal digits of d < 10^24 (n = decimal_digits(d); more: zero-padded) to [p, p + n), n <= 24.
void write_digits(char* p, std::uint64_t d, int n) {
  char buf[24];
  std::uint64_t w = digits8(static_cast<std::uint32_t>(d % 100000000));
  std::memcpy(buf + 16, &w, 8);
  if (n > 8) {
    const std::uint64_t rest = d / 100000000;
    w = digits8(static_cast<std::uint32_t>(rest % 100000000));
    std::memcpy(buf + 8, &w, 8);
    if (n > 16) {
      w = digits8(static_cast<std::uint32_t>(rest / 100000000));
      std::memcpy(buf, &w, 8);
    }
  }
  std::memcpy(p, buf + 24 - n, static_cast<std::size_t>(n));
}
#else
// The n >= 1 last decimal digits of d (n = decimal_digits(d): all of them; more:
// zero-padded), right to left into [p, p + n).
void write_digits(char* p, std::uint64_t d, int n) {
  char* e = p + n;
  while (n >= 2) {
    e -= 2;
    n -= 2;
    std::memcpy(e, kDigitPairs + 2 * (d % 100), 2);
    d /= 100;
  }
  if (n) *--e = static_cast<char>('0' + d % 10);
}
#endif

}  // namespace

char* shortest_chars(char* first, double v) {
  // The shortest round-trip digits are those of the fewest decimal places at which an
  // integer N has N / 10^f inside the rounding interval of v = m 2^-s, whose ends are
  // (2m -+ 1) / 2^(s+1) (inclusive for even m: round-half-even reads them back to v);
  // of those the one nearest v, ties to even (Ryu's choice, which libstdc++'s to_chars
  // uses). For m not a power of two the interval is symmetric, so the nearest N is in
  // it whenever any N is. Exact in 128 bits for 2m + 1 < 2^54 and f <= 21
  // (2^54 10^21 < 2^127).
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const std::uint64_t frac = bits & ((1ULL << 52) - 1);
  const int bexp = static_cast<int>((bits >> 52) & 0x7ff);
  // Zero, subnormals, infinities and NaN, powers of two (asymmetric interval), |v| >= 2^52
  // (integers without a fraction bit): std::to_chars.
  if (bexp == 0 || bexp == 0x7ff || frac == 0 || bexp >= 1023 + 52) return std::to_chars(first, first + 24, v).ptr;
  const std::uint64_t m = frac | (1ULL << 52);
  const int s = 1075 - bexp;  // v = m 2^-s, s >= 1
  if (s > 120) return std::to_chars(first, first + 24, v).ptr;
  const bool inclusive = (m & 1) == 0;
  // Decimal exponent: 10^k <= |v| < 10^(k+1) for k = k_est or k_est + 1, so f = 16 - k_est
  // decimal places give 17 or 18 significant digits, always enough to round-trip.
  const int k_est = ((bexp - 1023) * 78913) >> 18;  // floor(e log10(2)) for |e| < 1650
  const int f = std::clamp(16 - k_est, 0, 21);
  // At f places the candidates are the integers in [lo, hi] = (2 m 10^f -+ 10^f) / 2^(s+1).
  const u128 pf = f <= 19 ? u128(kPow10[f]) : u128(kPow10[19]) * kPow10[f - 19];
  const u128 a = f <= 19 ? u128(m) * kPow10[f] : u128(m) * pf;  // v 10^f = a / 2^s
  const u128 lo_num = (a << 1) - pf, hi_num = (a << 1) + pf;
  const u128 mask = (u128(1) << (s + 1)) - 1;
  u128 lo_q = lo_num >> (s + 1), hi_q = hi_num >> (s + 1);
  if ((lo_num & mask) != 0 || !inclusive) ++lo_q;                  // ceil, or strictly above
  if ((hi_num & mask) == 0 && !inclusive) --hi_q;                   // strictly below
  if (lo_q > hi_q || hi_q >= u128(kPow10[19])) return std::to_chars(first, first + 24, v).ptr;  // (f clamped: |v| < 1e-5)
  std::uint64_t nlo = static_cast<std::uint64_t>(lo_q), nhi = static_cast<std::uint64_t>(hi_q);
  // Drop decimal places while a candidate is left: [ceil(lo / 10^j), floor(hi / 10^j)].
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
    // The nearest to v of several, ties to even: v 10^(f-j) = (q0 + rem / 2^s) / 10^j.
    const std::uint64_t q0 = static_cast<std::uint64_t>(a >> s);
    const u128 rem = a & ((u128(1) << s) - 1);
    const u128 half = u128(1) << (s - 1);
    bool up, tie;
    if (j == 0) {
      d = q0;
      up = rem > half;
      tie = rem == half;
    } else {
      const std::uint64_t p10 = kPow10[j], h = p10 / 2;
      d = q0 / p10;
      const std::uint64_t r = q0 % p10;
      up = r > h || (r == h && rem != 0);
      tie = r == h && rem == 0;
    }
    if (up || (tie && (d & 1))) ++d;
  }
  int e = j - f;
  while (d % 10 == 0 && d != 0) {
    d /= 10;
    ++e;
  }
  if (d == 0) return std::to_chars(first, first + 24, v).ptr;  // not reached for normal v
  const int n = decimal_digits(d);
  const int x = e + n - 1;  // scientific exponent
  const int ax = x < 0 ? -x : x;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (ax < 100 ? 2 : 3);
  const int fix_len = e >= 0 ? n + e : (n > -e ? n + 1 : 2 - e);
  char* p = first;
  if (bits >> 63) *p++ = '-';
  if (fix_len <= sci_len) {
    if (e >= 0) {
      // An integer below 2^52: the value itself (to_chars prints such integers exactly).
      write_digits(p, d, n);
      p += n;
      for (int i = 0; i < e; ++i) *p++ = '0';
    } else if (n > -e) {
      const int ip = n + e;  // digits before the point
      write_digits(p + 1, d, n);
      for (int i = 0; i < ip; ++i) p[i] = p[i + 1];
      p[ip] = '.';
      p += n + 1;
    } else {
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -e - n; ++i) *p++ = '0';
      write_digits(p, d, n);
      p += n;
    }
  } else {
    write_digits(p + 1, d, n);
    p[0] = p[1];
    if (n > 1) {
      p[1] = '.';
      p += n + 1;
    } else {
      p += 1;
    }
    *p++ = 'e';
    *p++ = x < 0 ? '-' : '+';
    if (ax < 100) {
      std::memcpy(p, kDigitPairs + 2 * ax, 2);
      p += 2;
    } else {
      *p++ = static_cast<char>('0' + ax / 100);
      std::memcpy(p, kDigitPairs + 2 * (ax % 100), 2);
      p += 2;
    }
  }
  return p;
}

std::string shortest(double v) {
  char buf[32];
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
