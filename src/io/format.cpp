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

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// The fast path's binary exponents: 2^be <= |v| < 2^(be+1), v = m 2^-s, s = 52 - be,
// 2^52 <= m < 2^53.
constexpr int kMinBe = -34, kMaxBe = 51;

// For each be: f, the fewest decimal places at which the rounding interval of v (width
// 2^-s) is wider than one unit (10^f > 2^s, so it holds an integer and the shortest
// digits have at most f places), and C = 10^f 2^(64-s) = 5^f 2^(f+64-s) (an integer:
// f + 64 - s >= 4; C < 10 2^64), so that V = m C = v 10^f 2^64 and the half width
// H = C / 2 are v 10^f and 2^-(s+1) 10^f in 64.64 fixed point, exactly.
struct Scale {
  std::uint64_t c_lo, c_hi;  // C
  int f;
};
struct ScaleTable {
  Scale at[kMaxBe - kMinBe + 1];
};
constexpr ScaleTable make_scales() {
  ScaleTable t{};
  for (int be = kMinBe; be <= kMaxBe; ++be) {
    const int s = 52 - be;
    int f = 0;
    u128 p10 = 1;
    while (p10 <= (u128(1) << s)) {
      p10 *= 10;
      ++f;
    }
    u128 c = 1;
    for (int i = 0; i < f; ++i) c *= 5;
    c <<= f + 64 - s;
    t.at[be - kMinBe] = Scale{static_cast<std::uint64_t>(c), static_cast<std::uint64_t>(c >> 64), f};
  }
  return t;
}
constexpr ScaleTable kScales = make_scales();
static_assert(kScales.at[0].f == 26 && kScales.at[kMaxBe - kMinBe].f == 1, "10^26 > 2^86 > 10^25, 10 > 2");
static_assert(kScales.at[kMaxBe - kMinBe].c_hi == 5 && kScales.at[kMaxBe - kMinBe].c_lo == 0, "C = 10 2^63 for s = 1");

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
#if !defined(__SSE2__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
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
#elif !defined(__SSE2__)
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

// The 16 ASCII digits of h8 10^8 + l8 (h8, l8 < 10^8), zero-padded, to [p, p + 16).
#if defined(__SSE2__)
// Four groups of 4 digits (h8 and l8 divmod 10^4), each in four 16-bit lanes, divided by
// 1000, 100, 10 and 1 at once (4g: exact for every g < 10^4 with these multipliers and
// shifts, floor(floor(4g M / 2^16) / 2^t); tests/io/shortest_check.cpp checks every 8-digit
// group), then digit k = g / 10^k - 10 (g / 10^(k+1)).
inline void digits16(char* p, std::uint64_t h8, std::uint64_t l8) {
  const __m128i v = _mm_set_epi64x(static_cast<long long>(l8), static_cast<long long>(h8));
  const __m128i q = _mm_srli_epi64(_mm_mul_epu32(v, _mm_set1_epi32(static_cast<int>(3518437209U))), 45);  // / 10^4
  const __m128i r = _mm_sub_epi32(v, _mm_mul_epu32(q, _mm_set1_epi32(10000)));
  const __m128i t = _mm_or_si128(q, _mm_slli_epi64(r, 32));     // 32-bit: qh rh ql rl
  const __m128i w = _mm_slli_epi16(_mm_packs_epi32(t, t), 2);    // 16-bit: 4qh 4rh 4ql 4rl ...
  const __m128i x = _mm_unpacklo_epi16(w, w);                    // qh qh rh rh ql ql rl rl
  const __m128i mul = _mm_setr_epi16(8389, 5243, 3277, -32768, 8389, 5243, 3277, -32768);
  const __m128i shift = _mm_setr_epi16(128, 2048, -32768, -32768, 128, 2048, -32768, -32768);  // 2^(16-t)
  const __m128i ten = _mm_set1_epi16(10);
  const auto digits = [&](__m128i g) {  // g: one group in lanes 0-3, another in 4-7
    const __m128i quot = _mm_mulhi_epu16(_mm_mulhi_epu16(g, mul), shift);  // g/1000 g/100 g/10 g
    return _mm_sub_epi16(quot, _mm_slli_epi64(_mm_mullo_epi16(quot, ten), 16));
  };
  const __m128i d = _mm_packus_epi16(digits(_mm_unpacklo_epi32(x, x)), digits(_mm_unpackhi_epi32(x, x)));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm_add_epi8(d, _mm_set1_epi8('0')));
}
#else
inline void digits16(char* p, std::uint64_t h8, std::uint64_t l8) {
  const std::uint64_t wh = digits8(static_cast<std::uint32_t>(h8)), wl = digits8(static_cast<std::uint32_t>(l8));
  std::memcpy(p, &wh, 8);
  std::memcpy(p + 8, &wl, 8);
}
#endif

}  // namespace

void detail::digits16_for_test(char* p, std::uint64_t h8, std::uint64_t l8) { digits16(p, h8, l8); }

char* shortest_chars(char* first, double v) {
  // The shortest round-trip digits are those of the fewest decimal places at which an
  // integer N has N / 10^f inside the rounding interval of v = m 2^-s, whose ends are
  // (2m -+ 1) / 2^(s+1) (inclusive for even m: round-half-even reads them back to v);
  // of those the one nearest v, ties to even (Ryu's choice, which libstdc++'s to_chars
  // uses). For m not a power of two the interval is symmetric, so the nearest N is in
  // it whenever any N is.
  //
  // Exact integer arithmetic in 64.64 fixed point (kScales): V = v 10^f 2^64 < 20 2^116
  // (v < 2^(be+1), 10^f < 10 2^s) and H = 10^f 2^(63-s), from f places (the interval
  // between 1 and 10 units wide) down.
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const std::uint64_t frac = bits & ((1ULL << 52) - 1);
  const int bexp = static_cast<int>((bits >> 52) & 0x7ff);
  // Zero, subnormals, infinities and NaN, powers of two (asymmetric interval), |v| >= 2^52
  // (integers without a fraction bit), |v| < 2^-34: std::to_chars.
  const unsigned idx = static_cast<unsigned>(bexp - (1023 + kMinBe));
  if (idx > unsigned(kMaxBe - kMinBe) || frac == 0) return std::to_chars(first, first + 24, v).ptr;
  const std::uint64_t m = frac | (1ULL << 52);
  const Scale& sc = kScales.at[idx];
  const u128 C = (u128(sc.c_hi) << 64) | sc.c_lo;
  const u128 V = u128(m) * sc.c_lo + (u128(m * sc.c_hi) << 64);  // m C; m c_hi < 2^57
  const u128 H = C >> 1;
  const u128 lo = V - H, hi = V + H;
  // The candidates at f places: [nlo, nhi] = [floor(lo) + 1, floor(hi)], at least one
  // (the interval is wider than 1). No end is an integer, so whether the ends belong
  // (even m) does not matter: (2m -+ 1) 10^f / 2^(s+1) has an odd 2m -+ 1 and 10^f only
  // f < s + 1 factors of 2.
  std::uint64_t nlo = static_cast<std::uint64_t>(lo >> 64) + 1, nhi = static_cast<std::uint64_t>(hi >> 64);
  // Drop decimal places while a candidate is left: [ceil(lo / 10^j), floor(hi / 10^j)]
  // (nested ceilings and floors of divisions by 10 compose, so one place at a time is
  // the same as j at once). Fewer than 10 candidates at j = 0: rarely more than one drop.
  // A multiple of 10 lies in [nlo, nhi] exactly when 10 floor(nhi / 10) >= nlo.
  int j = 0;
  for (std::uint64_t q = nhi / 10; q * 10 >= nlo; q = nhi / 10) {
    nhi = q;
    nlo = (nlo + 9) / 10;
    ++j;
  }
  std::uint64_t d;
  if (nlo == nhi) {
    d = nlo;  // the only candidate (always so for j >= 1: the interval is 10^-j of 1..10 units wide)
  } else {
    // j = 0: the nearest to v of several, ties to even: v 10^f = q0 + fr / 2^64.
    const std::uint64_t q0 = static_cast<std::uint64_t>(V >> 64), fr = static_cast<std::uint64_t>(V);
    d = q0 + (fr > (1ULL << 63) || (fr == (1ULL << 63) && (q0 & 1)) ? 1 : 0);
  }
  // d lies in [nlo, nhi], which holds no multiple of 10 (else j would be larger): its
  // last digit is not 0, so d's n digits are the significant ones.
  const int n = decimal_digits(d);
  if (n > 17) return std::to_chars(first, first + 24, v).ptr;  // not reached (17 digits always do)
  const int e = j - sc.f;   // v = d 10^e
  const int x = e + n - 1;  // scientific exponent, -11 <= x <= 15
  char* p = first;
  *p = '-';
  p += bits >> 63;
  // to_chars takes the fixed form where it is not longer than the scientific one, which
  // here (a two-digit exponent) is n + (n > 1) + 4 characters long. The 17 digits of
  // d 10^(17-n) (d's n digits, then zeros) go to q with fixed-size stores.
  enum { kInteger, kPoint, kZeros, kScientific } form;
  char* q;
  if (x >= 0 && e <= 4 + (n > 1 ? 1 : 0)) {
    form = e >= 0 ? kInteger : kPoint;
    q = p;
  } else if (x < 0 && x >= (n > 1 ? -4 : -3)) {
    form = kZeros;  // 0. then -x - 1 <= 3 zeros, then the n digits
    std::memcpy(p, "0.000000", 8);
    q = p + 1 - x;
  } else {
    form = kScientific;
    q = p + 1;
  }
  const std::uint64_t d17 = d * kPow10[17 - n];
  const std::uint64_t c0 = d17 / 10000000000000000ULL;
  const std::uint64_t r16 = d17 - c0 * 10000000000000000ULL;
  const std::uint64_t h8 = r16 / 100000000, l8 = r16 - h8 * 100000000;
  q[0] = static_cast<char>('0' + c0);
  digits16(q + 1, h8, l8);
  switch (form) {
    case kInteger:
      return p + x + 1;  // x + 1 <= 16 digits (|v| < 2^52): d's, then the padding zeros
    case kPoint: {
      // x + 1 digits, the point, -e digits: the tail moved up by one (16 bytes; -e <= 16).
      char tail[16];
      std::memcpy(tail, p + x + 1, 16);
      p[x + 1] = '.';
      std::memcpy(p + x + 2, tail, 16);
      return p + n + 1;
    }
    case kZeros:
      return q + n;
    case kScientific:
      break;
  }
  p[0] = p[1];
  p[1] = '.';
  p += n > 1 ? n + 1 : 1;
  const int ax = x < 0 ? -x : x;
  const char ex[4] = {'e', x < 0 ? '-' : '+', kDigitPairs[2 * ax], kDigitPairs[2 * ax + 1]};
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
