// Text helpers shared by the sweep's files (private to src/study/).
#pragma once

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

namespace tl::sweep::detail {

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// A finite number spelled exactly by s (strtod), else nothing.
inline std::optional<double> to_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// Line breaks as spaces, trimmed: a message for one CSV field.
inline std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return trim(s);
}

}  // namespace tl::sweep::detail
