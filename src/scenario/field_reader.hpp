// Private to the loader: the field visitor that reads a YAML section into the
// structs, walking the same describe() functions that `tractionlab schema` and
// validate() walk (scenario.hpp, the controllers' headers).
//
// A section is walked twice: first to collect its keys (the allowed set for the
// "unknown key" message, and which keys belong to another variant: another
// tire model, another controller type), then to read and check each value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <initializer_list>
#include <deque>
#include <map>
#include <memory>
#include <algorithm>
#include <span>
#include <sstream>
#include <string>
#include <optional>
#include <type_traits>
#include <vector>

#include "reader.hpp"

namespace tl {

/// "a0, a1, ..., a17" -> "a0..a17" (runs of one prefix numbered from 0).
std::string key_summary(const std::vector<std::string>& keys);

class FieldReader {
 public:
  FieldReader(const Reader& r, unsigned model) : r_(r), model_(model) {}

  /// Walk `fn` over the section at `node` (`path`): keys first, then values.
  template <class F>
  void read_section(const YAML::Node& node, const std::string& path, F&& fn, std::vector<std::string> extra_keys = {}) {
    frames_.push_back(frame(node, path));
    Frame& f = frames_.back();
    f.collect = true;
    fn();
    std::vector<std::string> keys = frames_.back().keys;
    keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
    std::vector<std::string> allowed = keys;
    for (const auto& [k, owner] : frames_.back().foreign)
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) allowed.push_back(k);
    r_.map(node, path, allowed);
    frames_.back().collect = false;
    fn();
    frames_.pop_back();
  }

  // One-shot modifiers of the next field.
  FieldReader& req(unsigned models) {
    req_ = (models & model_) != 0;
    return *this;
  }
  FieldReader& def(const char*) { return *this; }

  bool given(const char* key) const { return static_cast<bool>(at(key)); }
  /// The node of `key` in the current section (const: reading never adds a key). A
  /// mapping's keys are indexed once a section (yaml-cpp's lookup compares every key
  /// as a converted string and builds a string stream for each absent one: most of a
  /// load's time, measured in docs/campaigns.md); the first key that matches, as
  /// yaml-cpp's lookup gives, and an undefined node for an absent key.
  YAML::Node at(const std::string& key) const {
    const Frame& f = top();
    if (!f.index) return static_cast<const YAML::Node&>(f.node)[key];
    for (const auto& [k, n] : *f.index)
      if (k == key) return n;
    return absent();
  }

  template <class F>
  void section(const char* key, const char*, F&& fn) {
    const bool req = take_req();
    if (collecting(key)) return;
    const YAML::Node n = at(key);
    if (!n) {
      if (req) r_.required(top().node, top().path, key);
      return;
    }
    read_section(n, sub(key), fn);
  }

  template <class F>
  void when(unsigned models, F&& fn) {
    if (models & model_) fn();
  }

  /// Keys of another vehicle model that are allowed but refused with a note.
  template <class F>
  void model_only(unsigned models, const char* note, F&& fn) {
    if (models & model_) return fn();
    if (top().collect) return fn();
    std::vector<std::string> keys;
    gather(fn, keys);
    for (const auto& k : keys)
      if (at(k)) r_.fail(at(k), sub(k), "'" + sub(k) + "' is for vehicle.model: car" + note);
  }

  /// Keys of one variant of the section (a tire model, a controller type).
  template <class F>
  void variant(bool active, const std::string& owner, const std::string& active_name, F&& fn) {
    Frame& f = top();
    if (active) {
      if (f.collect) {
        const std::size_t before = f.keys.size();
        fn();
        f.active_keys.insert(f.active_keys.end(), frames_.back().keys.begin() + static_cast<long>(before), frames_.back().keys.end());
        f.active_name = active_name;
        return;
      }
      return fn();
    }
    std::vector<std::string> keys;
    gather(fn, keys);
    if (f.collect) {
      for (const auto& k : keys) f.foreign.push_back({k, owner});
      return;
    }
    for (const auto& k : keys) {
      if (!at(k) || std::find(f.active_keys.begin(), f.active_keys.end(), k) != f.active_keys.end()) continue;
      r_.fail(at(k), sub(k), "'" + sub(k) + "' belongs to " + owner + " (expected " + key_summary(f.active_keys) +
                                      " for " + f.active_name + ")");
    }
  }

  template <class Pred>
  void rule(std::initializer_list<const char*> keys, bool at_key, Pred&& pred, const std::string& message) {
    if (top().collect) return;
    if (KeyTrace* t = r_.trace()) t->rule_sections.push_back(top().path);  // (its predicate may read any key of the section)
    if (pred()) return;
    const char* k = *(keys.end() - 1);
    for (const char* c : keys)
      if (at(c)) {
        k = c;
        break;
      }
    if (!at_key) k = *keys.begin();
    const YAML::Node n = at_key && at(k) ? at(k) : top().node;
    std::string msg = message;
    for (auto i = msg.find("{P}"); i != std::string::npos; i = msg.find("{P}")) msg.replace(i, 3, top().path);
    r_.fail(n, sub(k), msg);
  }

  // Fields. T is double or std::optional<double>.
  template <class T>
  void number(const char* key, T& x, const char*, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      x = r_.number(n, p);
      note(p, KeyTrace::Check::Number, x);
    });
  }
  template <class T>
  void positive(const char* key, T& x, const char*, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      x = r_.positive(n, p);
      note(p, KeyTrace::Check::Positive, x);
    });
  }
  template <class T>
  void nonneg(const char* key, T& x, const char*, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      x = r_.nonneg(n, p);
      note(p, KeyTrace::Check::Nonneg, x);
    });
  }
  template <class T>
  void open(const char* key, T& x, double lo, double hi, const char*, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      x = r_.in_open(n, p, lo, hi);
      note(p, KeyTrace::Check::Open, x, lo, hi);
    });
  }
  void closed(const char* key, double& x, double lo, double hi, const char*, const char*, const char* note = "");
  void at_most(const char* key, double& x, double hi, const char*, const char*, const char* note);
  void positive_or_auto(const char* key, std::optional<double>& x, const char*, const char*);
  void nonneg_or_auto(const char* key, std::optional<double>& x, const char*, const char*);
  void window_or_auto(const char* key, std::optional<double>& from, std::optional<double>& until, const char*, const char*);
  void window(const char* key, std::optional<double>& from, std::optional<double>& until, const char*, const char*);
  template <class Get, class Set>
  void open_set(const char* key, double lo, double hi, const char*, const char*, Get&&, Set&& set) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      const double v = r_.in_open(n, p, lo, hi);
      set(v, [&](const std::string& what) { r_.fail(n, p, expand_key(what, p)); });
    });
  }
  template <class Get, class Set>
  void nonneg_set(const char* key, const char*, const char*, Get&&, Set&& set) {
    field(key, [&](const YAML::Node& n, const std::string& p) { set(r_.nonneg(n, p)); });
  }
  void flag(const char* key, bool& x, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) { x = r_.boolean(n, p); });
  }
  void text(const char* key, std::string& x, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) { x = r_.string(n, p); });
  }
  template <class E>
  void choice(const char* key, E& x, std::span<const Named<E>> table, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      std::vector<std::string> names;
      for (const auto& row : table) names.push_back(row.name);
      x = find_named(table, r_.choice(n, p, names))->value;
    });
  }
  template <class E, std::size_t N>
  void choice(const char* key, E& x, const Named<E> (&table)[N], const char* m) {
    choice(key, x, std::span<const Named<E>>(table, N), m);
  }
  template <class E>
  void choice(const char* key, E& x, std::initializer_list<Named<E>> table, const char* m) {
    choice(key, x, std::span<const Named<E>>(table.begin(), table.size()), m);
  }
  template <std::size_t N>
  void choice_text(const char* key, std::string& x, const Named<std::string_view> (&table)[N], const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      std::vector<std::string> names;
      for (const auto& row : table) names.push_back(row.name);
      x = r_.choice(n, p, names);
    });
  }
  void schedule(const char* key, Schedule& x, Schedule::Kind kind, const char*, const char*) { sched(key, x, kind, false, false); }
  void schedule_nonneg(const char* key, Schedule& x, Schedule::Kind kind, const char*, const char*) { sched(key, x, kind, false, true); }
  void schedule_positive(const char* key, Schedule& x, Schedule::Kind kind, const char*, const char*) { sched(key, x, kind, true, false); }
  void schedule_unit(const char* key, Schedule& x, const char*, const char*);
  template <class I>
  void whole(const char* key, I& x, double lo, double hi, const char* noun, bool positive_first, const char*, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) { x = whole_value(n, p, lo, hi, noun, positive_first); });
  }
  /// A mapping NAME: number or text (a plugin's params): the values as written.
  void params(const char* key, std::map<std::string, std::string>& x, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) { read_params(n, p, x); });
  }
  /// A list of numbers [x0, x1, ...] of the given shape (each value FILE:LINE:COL).
  void numbers(const char* key, std::vector<double>& x, const NumberList& shape, const char*, const char*) {
    field(key, [&](const YAML::Node& n, const std::string& p) { x = number_list(n, p, shape); });
  }
  /// Keys the loader reads itself (their rows are in the schema for the docs).
  void custom(const char* key, const char*, const char*, const char*, const char*) {
    take_req();
    collecting(key);
  }

 private:
  using Index = std::vector<std::pair<std::string, YAML::Node>>;
  struct Frame {
    YAML::Node node;
    std::shared_ptr<const Index> index;  // a mapping's scalar keys, in order (none: not a mapping)
    std::string path;
    bool collect = true;
    std::vector<std::string> keys;
    std::vector<std::pair<std::string, std::string>> foreign;  // key, owner
    std::vector<std::string> active_keys;
    std::string active_name;
  };
  static Frame frame(const YAML::Node& n, const std::string& p) {
    Frame f;
    f.node = n;
    f.path = p;
    if (n.IsDefined() && n.IsMap()) {
      auto index = std::make_shared<Index>();
      for (auto it = n.begin(); it != n.end(); ++it)
        if (it->first.IsScalar()) index->emplace_back(it->first.Scalar(), it->second);
      f.index = std::move(index);
    }
    return f;
  }
  static const YAML::Node& absent() {
    static const YAML::Node undefined(YAML::NodeType::Undefined);
    return undefined;
  }
  Frame& top() { return frames_.back(); }
  const Frame& top() const { return frames_.back(); }
  std::string sub(const std::string& key) const { return top().path.empty() ? key : top().path + "." + key; }
  bool take_req() {
    const bool r = req_;
    req_ = false;
    return r;
  }
  // In the key pass: record the key, and tell the caller to stop.
  bool collecting(const char* key) {
    if (!top().collect) return false;
    top().keys.push_back(key);
    return true;
  }
  template <class F>
  void field(const char* key, F&& read) {
    const bool req = take_req();
    if (collecting(key)) return;
    const YAML::Node n = at(key);
    if (!n) {
      if (req) r_.required(top().node, top().path, key);
      return;
    }
    read(n, sub(key));
  }
  // The keys fn declares, without reading anything.
  template <class F>
  void gather(F&& fn, std::vector<std::string>& keys) {
    Frame g;
    g.node = top().node;
    g.index = top().index;
    g.path = top().path;
    frames_.push_back(std::move(g));
    fn();
    keys = frames_.back().keys;
    frames_.pop_back();
  }
  static std::string expand_key(std::string what, const std::string& path) {
    for (auto i = what.find("{K}"); i != std::string::npos; i = what.find("{K}")) what.replace(i, 3, path);
    return what;
  }
  void sched(const char* key, Schedule& x, Schedule::Kind kind, bool pos, bool nonneg) {
    field(key, [&](const YAML::Node& n, const std::string& p) {
      x = r_.schedule(n, p, kind, pos, nonneg);
      if (n.IsScalar()) note(p, pos ? KeyTrace::Check::Positive : nonneg ? KeyTrace::Check::Nonneg : KeyTrace::Check::Number, x);
    });
  }
  // A key a simple field reader stored (its check alone decides the value: KeyTrace).
  template <class T>
  void note(const std::string& p, KeyTrace::Check check, T& x, double lo = 0.0, double hi = 0.0) const {
    KeyTrace* t = r_.trace();
    if (!t) return;
    KeyTrace::Key* k = t->find(p);
    if (!k) return;
    ++k->simple;
    k->check = check;
    k->lo = lo;
    k->hi = hi;
    k->at = &x;
    if constexpr (std::is_same_v<T, double>) k->field = KeyTrace::Field::Double;
    else if constexpr (std::is_same_v<T, std::optional<double>>) k->field = KeyTrace::Field::Optional;
    else if constexpr (std::is_same_v<T, Schedule>) k->field = KeyTrace::Field::Schedule;
    else static_assert(sizeof(T) == 0, "a field of another type");
  }
  std::vector<double> number_list(const YAML::Node& n, const std::string& p, const NumberList& shape) const;
  void read_params(const YAML::Node& n, const std::string& p, std::map<std::string, std::string>& x) const;
  int whole_value(const YAML::Node& n, const std::string& p, double lo, double hi, const char* noun, bool positive_first) const;

  const Reader& r_;
  unsigned model_;
  bool req_ = false;
  std::deque<Frame> frames_;  // deque: references stay valid while nested sections push
};

}  // namespace tl
