// The core's parallel loops: one process-wide pool of worker threads that sleep between loops.
//
// Every parallel loop of the core writes per-item results, or per-worker counts merged
// afterwards by order-independent operations (integer sums, minimum, maximum), so its output is
// the same for any thread count (test_thread_count).
//
// Not OpenMP: libgomp's threads spin after each loop unless OMP_WAIT_POLICY=passive is in the
// environment before the process starts, and beside the filters in one nodelet manager, or a
// second test on a 2-core machine, a spinning thread takes the core they need (process_bag on a
// busy 2-core machine ran twice as long as on one thread). Work is handed out in chunks as
// threads free up: a loop split evenly would wait for a preempted thread's whole share.
#pragma once

#include <cstdint>
#include <functional>

namespace asv_map_maintenance {

/// The threads a loop may use: `configured` when positive, else every core this process may run
/// on (its CPU affinity, e.g. under taskset).
int workerThreads(int configured);

/// Runs body(begin, end, worker) over [0, n) in chunks of at most `chunk` items on up to
/// `threads` threads, the caller being one of them; `worker` in [0, threads) names the thread
/// (for per-worker scratch and counts). Returns when every chunk is done; an exception thrown by
/// the body is rethrown here. Serial (worker 0) for threads <= 1, a single chunk, or a call from
/// inside another loop or while another thread's loop runs.
void parallelFor(std::int64_t n, std::int64_t chunk, int threads,
                 const std::function<void(std::int64_t, std::int64_t, int)>& body);

}  // namespace asv_map_maintenance
