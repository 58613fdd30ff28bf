#include "ssao/raster/parallel.h"

#include <algorithm>
#include <optional>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace ssao {

int hardware_threads() {
    return std::max(1u, std::thread::hardware_concurrency());
}

void parallel_chunks(int threads, int count, int grain, const std::function<void(int, int)>& body) {
    if (count <= 0) return;
    grain = std::max(1, grain);
    const int chunks = (count + grain - 1) / grain;
    if (threads <= 1 || chunks == 1) {
        for (int c = 0; c < chunks; ++c) body(c * grain, std::min(count, (c + 1) * grain));
        return;
    }
    // A fixed chunk list handed out one at a time: the two vCPUs here are not equally fast, so
    // static halves would finish at the slower core's pace.
    // More threads than cores is allowed (tests run 8 on 2 cores to shake out ordering bugs); the
    // scoped limit lets the arena really have them instead of TBB's default cap.
    std::optional<tbb::global_control> allow;
    if (threads > hardware_threads())
        allow.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<int>(0, chunks, 1),
            [&](const tbb::blocked_range<int>& r) {
                for (int c = r.begin(); c != r.end(); ++c)
                    body(c * grain, std::min(count, (c + 1) * grain));
            },
            tbb::simple_partitioner());
    });
}

} // namespace ssao
