// Numbers and strings as the output files print them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace tl::io {

/// The shortest text that reads back to the same double (std::to_chars).
std::string shortest(double v);

/// The room shortest_chars needs at `first`: it writes (and reads back) with fixed-size
/// copies, within the 34 bytes from `first`; bytes past the returned end are scratch.
inline constexpr int kShortestRoom = 40;

/// The same characters as std::to_chars(first, last, v) (the shortest round-trip form,
/// fixed or scientific, whichever is shorter, fixed on a tie; at most 24 characters),
/// written to `first`, which must have room for kShortestRoom bytes; returns the end.
/// Most doubles of a time series (normal, 2^-34 <= |v| < 2^52, not a power of two) take
/// an exact 64.64 fixed-point integer path of about a third of to_chars' instructions;
/// every other value (zero, subnormals, infinities, NaN, powers of two, |v| < 2^-34 or
/// |v| >= 2^52) goes to std::to_chars.
char* shortest_chars(char* first, double v);

namespace detail {
/// shortest_chars' digit writer, for tests/io/shortest_check.cpp: the 16 digits of
/// h8 10^8 + l8 (h8, l8 < 10^8, zero-padded) to [p, p + 16).
void digits16_for_test(char* p, std::uint64_t h8, std::uint64_t l8);
}  // namespace detail

/// A metric value for JSON: null for empty or non-finite, else shortest().
std::string json_number(const std::optional<double>& v);

/// A JSON string literal: quotes, backslashes and control characters escaped.
std::string json_string(const std::string& s);

/// A value for a table: "null" for empty, else printed with `prec` significant digits.
std::string table_number(const std::optional<double>& v, int prec = 4);

}  // namespace tl::io
