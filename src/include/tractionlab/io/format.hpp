// Numbers and strings as the output files print them.
#pragma once

#include <optional>
#include <string>

namespace tl::io {

/// The shortest text that reads back to the same double (std::to_chars).
std::string shortest(double v);

/// The same characters as std::to_chars(first, last, v) (the shortest round-trip form,
/// fixed or scientific, whichever is shorter, fixed on a tie), written to `first`, which
/// must have room for 24 characters; returns the end. Most doubles of a time series
/// (normal, 1e-5 <= |v| < 2^52, not a power of two) take an exact 128-bit integer path
/// of about a quarter of to_chars' instructions; every other value goes to std::to_chars.
char* shortest_chars(char* first, double v);

/// A metric value for JSON: null for empty or non-finite, else shortest().
std::string json_number(const std::optional<double>& v);

/// A JSON string literal: quotes, backslashes and control characters escaped.
std::string json_string(const std::string& s);

/// A value for a table: "null" for empty, else printed with `prec` significant digits.
std::string table_number(const std::optional<double>& v, int prec = 4);

}  // namespace tl::io
