// Thread counts of the core's parallel loops (OpenMP). Every parallel loop of the core writes
// per-item results or sums in a fixed order, so its output is the same for any thread count.
#pragma once

#include <omp.h>

namespace asv_map_maintenance {

/// The threads a loop may use: `configured` when positive, else all cores (OpenMP's default,
/// which follows the process' CPU affinity and OMP_NUM_THREADS).
inline int workerThreads(int configured) {
  return configured > 0 ? configured : omp_get_max_threads();
}

}  // namespace asv_map_maintenance
