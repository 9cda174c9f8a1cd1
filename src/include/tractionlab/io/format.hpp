// Numbers and strings as the output files print them.
#pragma once

#include <optional>
#include <string>

namespace tl::io {

/// The shortest text that reads back to the same double (std::to_chars).
std::string shortest(double v);

/// A metric value for JSON: null for empty or non-finite, else shortest().
std::string json_number(const std::optional<double>& v);

/// A JSON string literal: quotes, backslashes and control characters escaped.
std::string json_string(const std::string& s);

/// A value for a table: "null" for empty, else printed with `prec` significant digits.
std::string table_number(const std::optional<double>& v, int prec = 4);

}  // namespace tl::io
