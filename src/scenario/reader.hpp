// Private to the loader: walks the YAML tree with the path of every node, so
// that a message can name FILE:LINE:COL, or the --set override a value came
// from. One number parser for every key (parse_number).
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "tractionlab/scenario/scenario.hpp"

namespace tl {

/// A decimal number as YAML writes one ([-+]digits[.digits][e[-+]digits]), finite;
/// nothing else (no hex, no inf or nan, no spaces). The same parser for every key.
std::optional<double> parse_number(std::string_view s);

/// The largest magnitude any number of a scenario may have.
inline constexpr double kMaxMagnitude = 1e9;

std::string join(const std::vector<std::string>& v);

/// What one load did with the values of some keys (the paths of a sweep's overrides):
/// how often the Reader read each as a number and otherwise, and the one simple field
/// reader that stored it (its check and the field). ParsedScenario::known_valid()
/// (loader.cpp) checks a run that changes only these numbers from it.
struct KeyTrace {
  enum class Check { Number, Positive, Nonneg, Open, Closed, AtMost };
  enum class Field { Double, Optional, Schedule };
  struct Key {
    std::string path;
    int numbers = 0, others = 0, simple = 0;  // Reader::number, other Reader reads, simple field readers
    Check check = Check::Number;
    double lo = 0.0, hi = 0.0;
    Field field = Field::Double;
    const void* at = nullptr;   // the field (in the scenario being read)
    std::ptrdiff_t offset = -1;  // its offset in the Scenario; -1: not inside it
  };
  std::vector<Key> keys;
  std::vector<std::string> rule_sections;  // sections where a rule of describe() ran
  Key* find(const std::string& path) {
    for (auto& k : keys)
      if (k.path == path) return &k;
    return nullptr;
  }
};

class Reader {
 public:
  Reader(std::string file, std::vector<Override> ov, std::set<std::string> created = {})
      : file_(std::move(file)), ov_(std::move(ov)), created_(std::move(created)) {}

  /// Fail at node n (FILE:LINE:COL), or name the override that wrote `path`.
  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& what) const;

  // A mapping with only the allowed keys, each once.
  void map(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const;
  static std::string where(const std::string& path) { return path.empty() ? "" : " in '" + path + "'"; }

  YAML::Node required(const YAML::Node& parent, const std::string& path, const std::string& key) const;
  double number(const YAML::Node& n, const std::string& path) const;
  double positive(const YAML::Node& n, const std::string& path) const;
  double nonneg(const YAML::Node& n, const std::string& path) const;
  double in_open(const YAML::Node& n, const std::string& path, double lo, double hi) const;
  std::string string(const YAML::Node& n, const std::string& path) const;
  std::string choice(const YAML::Node& n, const std::string& path, const std::vector<std::string>& options) const;
  bool boolean(const YAML::Node& n, const std::string& path) const;
  // A number (a constant) or a list of [x, y] pairs with x strictly increasing.
  Schedule schedule(const YAML::Node& n, const std::string& path, Schedule::Kind kind, bool y_positive, bool y_nonneg) const;

  const std::string& file() const { return file_; }
  /// The trace of this load's reads of some keys (none: not traced).
  KeyTrace* trace() const { return trace_; }
  void set_trace(KeyTrace* t) { trace_ = t; }
  /// Whether a --set override wrote `path` (or a key below it).
  bool overridden(const std::string& path) const {
    for (const auto& o : ov_)
      if (o.path == path || o.path.rfind(path + ".", 0) == 0) return true;
    return false;
  }

 private:
  std::string file_;
  std::vector<Override> ov_;
  std::set<std::string> created_;  // paths that only the overrides created
  KeyTrace* trace_ = nullptr;
  void note(const std::string& path, bool number) const {
    if (!trace_) return;
    if (KeyTrace::Key* k = trace_->find(path)) ++(number ? k->numbers : k->others);
  }
};

}  // namespace tl
