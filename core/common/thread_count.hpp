// The one rule for a `threads` option: a positive count is taken as given, 0 (or less) means
// the machine's hardware concurrency, and never fewer than one thread.
#pragma once

#include <algorithm>
#include <thread>

namespace tetmesh {

inline int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace tetmesh
