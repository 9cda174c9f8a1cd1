#include "tractionlab/study/sweep_spec.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "sweep_text.hpp"
#include "tractionlab/io/format.hpp"

namespace tl::sweep {

using detail::to_number;
using detail::trim;
using io::shortest;

namespace {

// Split at commas outside [], {}, () and quotes: YAML values may hold lists.
std::vector<std::string> split_top(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (char c : s) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      --depth;
    } else if (c == sep && depth == 0) {
      out.push_back(trim(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(trim(cur));
  return out;
}

// Digits after the decimal point of a plain number ("0.10" -> 2); -1 for exponent forms.
int decimals_of(const std::string& s) {
  if (s.find_first_of("eE") != std::string::npos) return -1;
  const auto dot = s.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
}

std::pair<std::string, std::string> split_key(const std::string& arg, const std::string& opt, const char* expected) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || trim(arg.substr(eq + 1)).empty())
    throw SweepError(opt + " " + arg + ": expected " + expected);
  const std::string key = trim(arg.substr(0, eq));
  for (const auto& part : split_top(key, '.'))
    if (part.empty()) throw SweepError(opt + " " + arg + ": empty key in path (expected key.path=...)");
  return {key, trim(arg.substr(eq + 1))};
}

}  // namespace

std::vector<std::string> range_values(double a, double b, double step, int decimals) {
  if (!(step != 0.0)) throw SweepError("the step must not be 0");
  const double q = (b - a) / step;
  if (q < -1e-9) throw SweepError("empty range (no value from a toward b with this step)");
  const double n = std::floor(q + 1e-9) + 1.0;
  if (n > 1e7) throw SweepError("more than 1e7 values in the range");
  std::vector<std::string> out;
  for (long i = 0; i < static_cast<long>(n); ++i) {
    const double v = a + static_cast<double>(i) * step;  // no accumulated error: one product per value
    char buf[64];
    if (decimals >= 0) std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    else std::snprintf(buf, sizeof buf, "%.15g", v);
    out.push_back(shortest(std::strtod(buf, nullptr) + 0.0));  // + 0.0: no "-0"
  }
  return out;
}

GridAxis parse_grid(const std::string& arg) {
  GridAxis g;
  g.spec = arg;
  auto [key, value] = split_key(arg, "--grid", "key=a:b:step or key=v1,v2,...");
  g.key = key;
  const auto parts = split_top(value, ':');
  if (parts.size() == 3 && value.find_first_of("[{") == std::string::npos) {
    const auto a = to_number(parts[0]), b = to_number(parts[1]), st = to_number(parts[2]);
    if (!a || !b || !st)
      throw SweepError("--grid " + arg + ": malformed range (expected key=a:b:step with three numbers)");
    try {
      g.values = range_values(*a, *b, *st, std::min({decimals_of(parts[0]), decimals_of(parts[1]), decimals_of(parts[2])}) < 0
                                               ? -1
                                               : std::max({decimals_of(parts[0]), decimals_of(parts[1]), decimals_of(parts[2])}));
    } catch (const SweepError& e) {
      throw SweepError("--grid " + arg + ": " + e.what());
    }
    return g;
  }
  if (parts.size() != 1 && value.find_first_of("[{") == std::string::npos)
    throw SweepError("--grid " + arg + ": malformed range (expected key=a:b:step)");
  for (const auto& v : split_top(value, ',')) {
    if (v.empty()) throw SweepError("--grid " + arg + ": empty value in the list (expected key=v1,v2,...)");
    g.values.push_back(v);
  }
  std::set<std::string> seen;
  for (const auto& v : g.values)
    if (!seen.insert(v).second) throw SweepError("--grid " + arg + ": value '" + v + "' given twice");
  return g;
}

VaryAxis parse_vary(const std::string& arg) {
  VaryAxis va;
  auto [key, value] = split_key(arg, "--vary", "key=uniform(a,b), key=normal(mean,sd) or key=choice(v1,v2,...)");
  va.key = key;
  Distribution& d = va.dist;
  d.spec = value;
  const auto open = value.find('(');
  if (open == std::string::npos || value.back() != ')')
    throw SweepError("--vary " + arg + ": malformed distribution (expected uniform(a,b), normal(mean,sd) or choice(v1,v2,...))");
  const std::string name = trim(value.substr(0, open));
  const auto args = split_top(value.substr(open + 1, value.size() - open - 2), ',');
  auto two_numbers = [&](const char* form) {
    if (args.size() != 2 || !to_number(args[0]) || !to_number(args[1]))
      throw SweepError("--vary " + arg + ": malformed distribution (expected " + form + " with two numbers)");
    d.a = *to_number(args[0]);
    d.b = *to_number(args[1]);
  };
  if (name == "uniform") {
    d.kind = Distribution::Kind::Uniform;
    two_numbers("uniform(a,b)");
    if (!(d.a < d.b)) throw SweepError("--vary " + arg + ": uniform(a,b) needs a < b");
  } else if (name == "normal") {
    d.kind = Distribution::Kind::Normal;
    two_numbers("normal(mean,sd)");
    if (!(d.b > 0.0)) throw SweepError("--vary " + arg + ": normal(mean,sd) needs sd > 0");
  } else if (name == "choice") {
    d.kind = Distribution::Kind::Choice;
    for (const auto& c : args) {
      if (c.empty()) throw SweepError("--vary " + arg + ": empty value in choice(...) (expected choice(v1,v2,...))");
      d.choices.push_back(c);
    }
  } else {
    throw SweepError("--vary " + arg + ": unknown distribution '" + name + "' (expected uniform, normal or choice)");
  }
  return va;
}

}  // namespace tl::sweep
