// Counts heap allocations made by this process through malloc, calloc, realloc and
// operator new (which calls malloc), so a test can assert that a code path allocates nothing.
#pragma once

#include <cstddef>

namespace passivearm::testing {

// Number of allocations since the program started.
std::size_t AllocationCount();

}  // namespace passivearm::testing
