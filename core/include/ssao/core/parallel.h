// Threading is a parameter: 1 means serial on the calling thread, no pool.
#pragma once

#include <functional>

namespace ssao {

// Number of hardware threads (at least 1).
int hardware_threads();

// Calls body(begin, end) over [0, count) in chunks of `grain`, handed out dynamically to `threads`
// workers (oneTBB task_arena). The chunking depends only on count and grain, never on threads, and
// every body must write disjoint outputs, so results cannot depend on scheduling.
void parallel_chunks(int threads, int count, int grain, const std::function<void(int, int)>& body);

} // namespace ssao
