#include "ssao/core/parallel.h"

#include <algorithm>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#endif

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace ssao {

int hardware_threads() {
    return std::max(1u, std::thread::hardware_concurrency());
}

int TaskList::take() {
    if (taken_.fetch_add(1, std::memory_order_relaxed) >= count_) return -1;
#if defined(__linux__)
    const bool from_back = both_ends_ && (sched_getcpu() & 1) != 0; // -1 (unknown) counts as odd
#else
    const bool from_back = false;
    (void)both_ends_;
#endif
    // At most count_ takes get here, so the two ends never hand out the same task.
    return from_back ? count_ - 1 - back_.fetch_add(1, std::memory_order_relaxed)
                     : front_.fetch_add(1, std::memory_order_relaxed);
}

namespace {

// One arena per thread count, created on first use and kept: a frame makes several parallel calls,
// and a fresh arena each time costs its set-up and the workers' moving over (a large share of a
// phase that lasts a millisecond). Never destroyed, so that no static destructor races TBB's own.
tbb::task_arena& arena_for(int threads) {
    static std::mutex lock;
    static auto* arenas = new std::vector<std::unique_ptr<tbb::task_arena>>();
    std::lock_guard<std::mutex> guard(lock);
    if (arenas->size() <= size_t(threads)) arenas->resize(size_t(threads) + 1);
    std::unique_ptr<tbb::task_arena>& a = (*arenas)[size_t(threads)];
    if (!a) {
        a = std::make_unique<tbb::task_arena>(threads);
        a->initialize();
    }
    return *a;
}

} // namespace

void parallel_chunks(int threads, int count, int grain, const std::function<void(int, int)>& body) {
    if (count <= 0) return;
    grain = std::max(1, grain);
    const int chunks = (count + grain - 1) / grain;
    if (threads <= 1 || chunks == 1) {
        for (int c = 0; c < chunks; ++c) body(c * grain, std::min(count, (c + 1) * grain));
        return;
    }
    // Chunks handed out one at a time, not in static halves: the two vCPUs here are not equally
    // fast, and static halves would finish at the slower core's pace.
    TaskList list(chunks);
    auto run = [&] {
        tbb::parallel_for(
            0, threads,
            [&](int) {
                for (int c = list.take(); c >= 0; c = list.take())
                    body(c * grain, std::min(count, (c + 1) * grain));
            },
            tbb::simple_partitioner());
    };
    if (threads <= hardware_threads()) {
        arena_for(threads).execute(run);
        return;
    }
    // More threads than cores is allowed (tests run 8 on 2 cores to shake out ordering bugs); the
    // scoped limit lets the arena really have them instead of TBB's default cap.
    tbb::global_control allow(tbb::global_control::max_allowed_parallelism, size_t(threads));
    tbb::task_arena arena(threads);
    arena.execute(run);
}

} // namespace ssao
