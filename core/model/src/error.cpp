#include "passivearm/model/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace passivearm {

void InvariantFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "passivearm: internal invariant failed: %s (%s:%d)\n", condition, file,
               line);
  std::abort();
}

}  // namespace passivearm
