// Data-parallel loops over index ranges, on a persistent thread pool (oneTBB).
#include "core/Parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>

namespace rf {

namespace {

/// One arena per requested concurrency, created on first use and kept for the process: the
/// workers behind them are TBB's global pool, started once.
tbb::task_arena& arenaFor(int threads) {
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<tbb::task_arena>> arenas;
    std::lock_guard<std::mutex> lock(mutex);
    auto& arena = arenas[threads];
    if (!arena)
        arena = threads > 0 ? std::make_unique<tbb::task_arena>(threads)
                            : std::make_unique<tbb::task_arena>();
    return *arena;
}

} // namespace

int parallelWorkers(int threads) {
    // More workers than cores would only wait on each other (and TBB warns about them).
    const int cores = std::max(1, tbb::info::default_concurrency());
    return threads <= 0 ? cores : std::min(threads, cores);
}

void runOnWorkers(int workers, const std::function<void()>& each) {
    workers = parallelWorkers(std::max(1, workers));
    if (workers == 1) {
        each();
        return;
    }
    arenaFor(workers).execute([&] {
        tbb::task_group group;
        for (int k = 1; k < workers; ++k)
            group.run([&] { each(); });
        each();
        group.wait();
    });
}

void parallelFor(size_t n, int threads, const std::function<void(size_t, size_t)>& body,
                 size_t grain) {
    if (n == 0)
        return;
    grain = std::max<size_t>(grain, 1);
    if (threads == 1 || n <= grain) {
        for (size_t begin = 0; begin < n; begin += grain)
            body(begin, std::min(n, begin + grain));
        return;
    }
    // Chunk k covers [k·grain, (k+1)·grain): simple_partitioner splits the range of chunk
    // numbers down to single chunks, so no chunk boundary depends on the scheduling.
    const size_t chunks = (n + grain - 1) / grain;
    arenaFor(threads <= 0 ? 0 : parallelWorkers(threads)).execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, chunks, 1),
            [&](const tbb::blocked_range<size_t>& r) {
                for (size_t k = r.begin(); k != r.end(); ++k)
                    body(k * grain, std::min(n, (k + 1) * grain));
            },
            tbb::simple_partitioner());
    });
}

} // namespace rf
