// How many worker threads a -j option asks for: the sweep, its check, the budget runs.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>

namespace passivearm::experiments {

// `jobs` threads (0: one per core), at most one per task and at least one.
inline int WorkerThreads(int jobs, size_t tasks) {
  const int wanted =
      jobs > 0 ? jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return static_cast<int>(std::max<size_t>(1, std::min<size_t>(wanted, tasks)));
}

}  // namespace passivearm::experiments
