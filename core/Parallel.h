// Data-parallel loops over index ranges, on a persistent thread pool (oneTBB).
#pragma once

#include <cstddef>
#include <functional>

namespace rf {

/// Elements per chunk of parallelFor: large enough that a chunk costs far more than handing it
/// to a worker, small enough that a 1M-element array splits into enough chunks for every core.
constexpr size_t kParallelGrain = 16384;

/// @brief Runs body(begin, end) over [0, n) cut into fixed chunks [k·grain, min((k+1)·grain, n)),
/// on at most `threads` workers (0 = every core; 1 = on the calling thread, in order; never
/// more than the machine's cores).
/// The chunks do not depend on the thread count, so a body that writes only its own range and
/// computes each element from its inputs alone gives the same bytes with any thread count.
/// The pool is created once and kept; each thread count gets its own arena. An exception thrown
/// by the body is rethrown on the calling thread (when several chunks throw, one of them).
void parallelFor(size_t n, int threads, const std::function<void(size_t, size_t)>& body,
                 size_t grain = kParallelGrain);

/// How many workers parallelFor uses for `threads` (at least 1).
int parallelWorkers(int threads);

/// Calls each() parallelWorkers(workers) times, on threads of the persistent pool (the calling
/// thread among them), as many at once as are free, and returns when every call has returned. For
/// calls that share the work out among themselves (a counter of work items, say): how many of them
/// run at the same time changes only how fast the work is done. each() must not throw.
void runOnWorkers(int workers, const std::function<void()>& each);

} // namespace rf
