// Enums read and written by name (configs, result files). Every enum E that appears in an
// Options struct's Serialize() has, beside its declaration,
//   constexpr std::array<NamedValue<E>, K> EnumNames(E) { ... }
// found by argument-dependent lookup, so one table gives both directions.
#pragma once

#include <array>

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

}  // namespace passivearm
