// The names of the scenario's closed sets, as written in a scenario file: one
// row per value, with a one-line meaning. The loader's choices, its messages,
// the CLI's usage text, `tractionlab schema` and docs/scenarios.md all read
// these tables; nothing else spells the names.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tl {

template <class E>
struct Named {
  const char* name;
  E value;
  const char* meaning;
};

/// The row of `value` in `table` (throws std::logic_error if the table lacks it).
template <class E>
const Named<E>& row_of(std::span<const Named<E>> table, E value) {
  for (const auto& r : table)
    if (r.value == value) return r;
  throw std::logic_error("a closed set's table lacks one of its values");
}

/// The value named `name`, or nullptr.
template <class E>
const Named<E>* find_named(std::span<const Named<E>> table, std::string_view name) {
  for (const auto& r : table)
    if (name == r.name) return &r;
  return nullptr;
}

/// "a, b, c": the names of a table in order.
template <class E>
std::string names_of(std::span<const Named<E>> table, const char* sep = ", ") {
  std::string out;
  for (const auto& r : table) out += (out.empty() ? "" : sep) + std::string(r.name);
  return out;
}

}  // namespace tl
