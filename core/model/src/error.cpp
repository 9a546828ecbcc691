#include "passivearm/model/error.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace passivearm {

std::string NumberText(double v, int significant_digits) {
  char text[64];
  const std::to_chars_result r =
      significant_digits > 0
          ? std::to_chars(text, text + sizeof text, v, std::chars_format::general,
                          std::min(significant_digits, 17))
          : std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

void InvariantFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "passivearm: internal invariant failed: %s (%s:%d)\n", condition, file,
               line);
  std::abort();
}

}  // namespace passivearm
