// Enums read and written by name (configs, result files). Every enum E that appears in an
// Options struct's Serialize() has, beside its declaration,
//   constexpr std::array<NamedValue<E>, K> EnumNames(E) { ... }
// found by argument-dependent lookup, so one table gives both directions.
#pragma once

#include <array>
#include <string>

#include "passivearm/model/error.hpp"

namespace passivearm {

template <typename E>
struct NamedValue {
  E value;
  const char* name;
};

// The name of `value` in its enum's table ("unknown" if missing).
template <typename E>
const char* NameOf(E value) {
  for (const auto& entry : EnumNames(value))
    if (entry.value == value) return entry.name;
  return "unknown";
}

// The value named `name`; throws InvalidInput naming `field` ("expected one of a, b, got 'c'").
template <typename E>
E ParseName(const std::string& name, const std::string& field) {
  std::string names;
  for (const auto& entry : EnumNames(E{})) {
    if (name == entry.name) return entry.value;
    names += (names.empty() ? "" : ", ") + std::string(entry.name);
  }
  ThrowExpected(field, "one of " + names, "'" + name + "'");
}

}  // namespace passivearm
