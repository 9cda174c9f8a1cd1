#include "reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace tl {

std::optional<double> parse_number(std::string_view s) {
  // The shape first (from_chars alone would also take "inf", "nan" and a prefix of "0x1p-3").
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return std::nullopt;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t ed = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++ed;
    if (ed == 0) return std::nullopt;
  }
  if (i != s.size()) return std::nullopt;
  // from_chars: correctly rounded, locale-free, no leading '+'.
  std::string_view body = s.substr(s[0] == '+' ? 1 : 0);
  double v = 0.0;
  const auto r = std::from_chars(body.data(), body.data() + body.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != body.data() + body.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

void Reader::fail(const YAML::Node& n, const std::string& path, const std::string& what) const {
  for (const auto& o : ov_) {
    const bool below = path == o.path || path.rfind(o.path + ".", 0) == 0 || path.rfind(o.path + "[", 0) == 0;
    // A node that only an override created (--set expect.nosuch.min=1 creates expect.nosuch).
    const bool created = o.path.rfind(path + ".", 0) == 0 && created_.count(path) != 0;
    if (below || created) throw ScenarioError("--set " + o.path + "=" + o.value + ": " + what);
  }
  YAML::Mark m = YAML::Mark::null_mark();
  try {
    if (n.IsDefined()) m = n.Mark();
  } catch (const YAML::Exception&) {  // a node below a missing one (validate() has no tree)
  }
  if (m.is_null()) m = YAML::Mark{};
  throw ScenarioError(file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + what);
}

void Reader::map(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
  if (!n.IsMap()) fail(n, path, (path.empty() ? std::string("scenario") : "'" + path + "'") + " must be a mapping (expected key: value lines)");
  // (A mapping has a few keys: the keys seen are a short list, and a key's dotted
  // path is built only for a message; a load reads every section through here.)
  std::vector<std::string> seen;
  seen.reserve(n.size());
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first, path, "a key must be a plain name");
    const std::string& key = it->first.Scalar();
    auto kp = [&] { return path.empty() ? key : path + "." + key; };
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      fail(it->first, kp(), "duplicate key '" + key + "'" + where(path) + " (expected each key once)");
    seen.push_back(key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      fail(it->first, kp(), "unknown key '" + key + "'" + where(path) + " (expected one of: " + join(allowed) + ")");
  }
}

YAML::Node Reader::required(const YAML::Node& parent, const std::string& path, const std::string& key) const {
  YAML::Node n = parent[key];
  if (!n) fail(parent, path.empty() ? key : path + "." + key, "missing required key '" + key + "'" + where(path));
  return n;
}

double Reader::number(const YAML::Node& n, const std::string& path) const {
  note(path, true);
  if (!n.IsScalar()) fail(n, path, "'" + path + "' must be a number");
  const std::string& s = n.Scalar();
  const std::optional<double> v = parse_number(s);
  if (!v) fail(n, path, "'" + path + "' must be a finite number, got '" + s + "'");
  // Physical quantities of a vehicle stay far inside this; beyond it products of
  // parameters (a gain times a mass times a speed squared) can overflow.
  if (std::abs(*v) > kMaxMagnitude)
    fail(n, path, "'" + path + "' must lie in [-1e9, 1e9] (no physical value of a scenario is larger), got " + s);
  return *v;
}

double Reader::positive(const YAML::Node& n, const std::string& path) const {
  const double v = number(n, path);
  if (!(v > 0.0)) fail(n, path, "'" + path + "' must be > 0, got " + n.Scalar());
  return v;
}

double Reader::nonneg(const YAML::Node& n, const std::string& path) const {
  const double v = number(n, path);
  if (!(v >= 0.0)) fail(n, path, "'" + path + "' must be >= 0, got " + n.Scalar());
  return v;
}

double Reader::in_open(const YAML::Node& n, const std::string& path, double lo, double hi) const {
  const double v = number(n, path);
  if (!(v > lo && v < hi)) {
    std::ostringstream os;
    os << "'" << path << "' must lie in (" << lo << ", " << hi << "), got " << n.Scalar();
    fail(n, path, os.str());
  }
  return v;
}

std::string Reader::string(const YAML::Node& n, const std::string& path) const {
  note(path, false);
  if (!n.IsScalar()) fail(n, path, "'" + path + "' must be a string");
  return n.Scalar();
}

std::string Reader::choice(const YAML::Node& n, const std::string& path, const std::vector<std::string>& options) const {
  const std::string s = string(n, path);
  for (const auto& o : options)
    if (o == s) return s;
  fail(n, path, "unknown " + path + " '" + s + "' (expected one of: " + join(options) + ")");
}

bool Reader::boolean(const YAML::Node& n, const std::string& path) const {
  note(path, false);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "on" || s == "yes") return true;
    if (s == "false" || s == "off" || s == "no") return false;
  }
  fail(n, path, "'" + path + "' must be true or false");
}

Schedule Reader::schedule(const YAML::Node& n, const std::string& path, Schedule::Kind kind, bool y_positive,
                          bool y_nonneg) const {
  Schedule s;
  s.kind = kind;
  auto check_y = [&](const YAML::Node& yn, const std::string& p) {
    if (y_positive) return positive(yn, p);
    if (y_nonneg) return nonneg(yn, p);
    return number(yn, p);
  };
  if (n.IsScalar()) {
    s.points.push_back({0.0, check_y(n, path)});
    return s;
  }
  if (!n.IsSequence() || n.size() == 0) fail(n, path, "'" + path + "' must be a number or a non-empty list of [x, value] pairs");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    const YAML::Node& e = n[i];
    if (!e.IsSequence() || e.size() != 2) fail(e, p, "'" + p + "' must be a pair [x, value]");
    const double x = number(e[0], p);
    const double y = check_y(e[1], p);
    if (!s.points.empty() && !(x > s.points.back().first))
      fail(e, p, "'" + p + "': breakpoints must be strictly increasing (got " + e[0].Scalar() + " after " +
                     std::to_string(s.points.back().first) + ")");
    s.points.push_back({x, y});
  }
  return s;
}

}  // namespace tl
