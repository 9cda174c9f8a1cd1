#include "field_reader.hpp"

#include <cctype>

namespace tl {

std::string key_summary(const std::vector<std::string>& keys) {
  // A run k0, k1, ..., kN of one prefix is written k0..kN.
  std::vector<std::string> out;
  for (std::size_t i = 0; i < keys.size();) {
    const std::string& k = keys[i];
    std::size_t d = k.size();
    while (d > 0 && std::isdigit(static_cast<unsigned char>(k[d - 1]))) --d;
    const std::string prefix = k.substr(0, d);
    std::size_t j = i;
    while (j < keys.size() && keys[j] == prefix + std::to_string(j - i)) ++j;
    if (d < k.size() && j - i >= 3) {
      out.push_back(keys[i] + ".." + keys[j - 1]);
      i = j;
    } else {
      out.push_back(k);
      ++i;
    }
  }
  return join(out);
}

void FieldReader::closed(const char* key, double& x, double lo, double hi, const char*, const char*, const char* note) {
  field(key, [&](const YAML::Node& n, const std::string& p) {
    x = r_.number(n, p);
    if (x < lo || x > hi) {
      std::ostringstream os;
      os << "'" << p << "' must lie in [" << lo << ", " << hi << "]" << note;
      r_.fail(n, p, os.str());
    }
    this->note(p, KeyTrace::Check::Closed, x, lo, hi);
  });
}

void FieldReader::at_most(const char* key, double& x, double hi, const char*, const char*, const char* note) {
  field(key, [&](const YAML::Node& n, const std::string& p) {
    x = r_.number(n, p);
    if (!(x <= hi)) {
      std::ostringstream os;
      os << "'" << p << "' must be <= " << hi << note;
      r_.fail(n, p, os.str());
    }
    this->note(p, KeyTrace::Check::AtMost, x, 0.0, hi);
  });
}

void FieldReader::positive_or_auto(const char* key, std::optional<double>& x, const char*, const char*) {
  field(key, [&](const YAML::Node& n, const std::string& p) {
    if (n.IsScalar() && n.Scalar() == "auto") x.reset();
    else x = r_.positive(n, p);
  });
}

void FieldReader::nonneg_or_auto(const char* key, std::optional<double>& x, const char*, const char*) {
  field(key, [&](const YAML::Node& n, const std::string& p) {
    if (n.IsScalar() && n.Scalar() == "auto") x.reset();
    else x = r_.nonneg(n, p);
  });
}

void FieldReader::window_or_auto(const char* key, std::optional<double>& from, std::optional<double>& until, const char*,
                                 const char*) {
  field(key, [&](const YAML::Node& a, const std::string& p) {
    if (a.IsScalar() && a.Scalar() == "auto") {
      from.reset();
      until.reset();
      return;
    }
    if (!a.IsSequence() || a.size() != 2) r_.fail(a, p, "'" + p + "' must be [t_on, t_off] in s, or auto");
    const double t0 = r_.number(a[0], p), t1 = r_.number(a[1], p);
    if (!(t1 > t0)) r_.fail(a, p, "'" + p + "' must have t_off > t_on");
    from = t0;
    until = t1;
  });
}

void FieldReader::window(const char* key, std::optional<double>& from, std::optional<double>& until, const char*, const char*) {
  field(key, [&](const YAML::Node& w, const std::string& p) {
    if (!w.IsSequence() || w.size() != 2) r_.fail(w, p, "'" + p + "' must be [t_from, t_to] in s");
    from = r_.nonneg(w[0], p);
    until = r_.nonneg(w[1], p);
    if (!(*until > *from)) r_.fail(w, p, "'" + p + "' must have t_to > t_from");
  });
}

void FieldReader::schedule_unit(const char* key, Schedule& x, const char*, const char*) {
  field(key, [&](const YAML::Node& n, const std::string& p) {
    x = r_.schedule(n, p, Schedule::Kind::Linear, false, true);
    for (const auto& pt : x.points)
      if (pt.second > 1.0) r_.fail(n, p, "'" + p + "' values must lie in [0, 1]");
  });
}

int FieldReader::whole_value(const YAML::Node& n, const std::string& p, double lo, double hi, const char* noun,
                             bool positive_first) const {
  std::ostringstream os;
  if (positive_first) {
    const double v = r_.positive(n, p);
    if (v != std::floor(v) || v < lo || v > hi) {
      os << "'" << p << "' must be a whole number of " << noun << " in [" << lo << ", " << hi << "]";
      r_.fail(n, p, os.str());
    }
    return static_cast<int>(v);
  }
  const double v = r_.number(n, p);
  if (!(v >= lo && v <= hi) || v != std::floor(v)) {
    os << "'" << p << "' must be a whole number in [" << lo << ", " << hi << "], got " << n.Scalar();
    r_.fail(n, p, os.str());
  }
  return static_cast<int>(v);
}

// A plugin's parameters: at most 64, each NAME ([A-Za-z_][A-Za-z0-9_]*, at most 63
// characters, so that --set controller.params.NAME=... can name it) to a scalar
// (a number or a text of at most 4096 bytes), kept as written.
void FieldReader::read_params(const YAML::Node& n, const std::string& p, std::map<std::string, std::string>& x) const {
  if (!n.IsMap()) r_.fail(n, p, "'" + p + "' must be a mapping of NAME: number or text");
  if (n.size() > 64) r_.fail(n, p, "'" + p + "' has " + std::to_string(n.size()) + " entries (expected at most 64)");
  x.clear();
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node k = it->first, val = it->second;
    const std::string name = k.IsScalar() ? k.Scalar() : std::string();
    bool ok = !name.empty() && name.size() <= 63 && !(name[0] >= '0' && name[0] <= '9');
    for (char c : name) ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
    if (!ok) r_.fail(k, p, "'" + p + "': a parameter name must be 1 to 63 characters of A-Z, a-z, 0-9, _, not starting with a digit");
    const std::string kp = p + "." + name;
    if (x.count(name)) r_.fail(k, kp, "'" + kp + "' is given twice (expected each parameter once)");
    if (!val.IsScalar() || val.Scalar().empty())  // (null, ~ and an empty value are YAML nulls, not scalars)
      r_.fail(val, kp, "'" + kp + "' must be a number or a text (expected NAME: VALUE, e.g. kp: 0.8)");
    if (val.Scalar().size() > 4096) r_.fail(val, kp, "'" + kp + "' is longer than 4096 bytes");
    x[name] = val.Scalar();
  }
}

std::vector<double> FieldReader::number_list(const YAML::Node& n, const std::string& p, const NumberList& shape) const {
  auto show = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  const std::string range = "[" + show(shape.lo) + ", " + show(shape.hi) + "]";
  const std::string expected = "a list of at least " + std::to_string(shape.min_size) + " numbers in " + range +
                               (shape.increasing ? ", strictly increasing from " + show(shape.lo) : "");
  if (!n.IsSequence()) r_.fail(n, p, "'" + p + "' must be a list of numbers [x0, x1, ...] (expected " + expected + ")");
  if (n.size() < shape.min_size)
    r_.fail(n, p, "'" + p + "' has " + std::to_string(n.size()) + " value" + (n.size() == 1 ? "" : "s") + " (expected " + expected + ")");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string pi = p + "[" + std::to_string(i) + "]";
    const double v = r_.number(e, pi);
    if (!(v >= shape.lo && v <= shape.hi)) r_.fail(e, pi, "'" + pi + "' must lie in " + range + ", got " + e.Scalar());
    if (shape.increasing && i == 0 && v != shape.lo)
      r_.fail(e, pi, "'" + pi + "' must be " + show(shape.lo) + ", got " + e.Scalar() + " (expected the table to start at " + show(shape.lo) + ")");
    if (shape.increasing && i > 0 && !(v > out.back()))
      r_.fail(e, pi, "'" + pi + "' must be greater than the value before it, got " + e.Scalar() + " after " + show(out.back()) +
                         " (expected strictly increasing values)");
    out.push_back(v);
  }
  return out;
}

}  // namespace tl
