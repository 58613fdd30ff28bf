// Threading is a parameter: 1 means serial on the calling thread, no pool.
#pragma once

#include <atomic>
#include <functional>

namespace ssao {

// Number of hardware threads (at least 1).
int hardware_threads();

// A list of `count` tasks handed out one at a time from both ends: a thread running on an
// even-numbered CPU takes the next task from the front, one on an odd-numbered CPU the next from
// the back. Where the tasks are ordered in space (rows, bands, tiles), each of two cores keeps to
// its own part of the image, the same part in every pass and every frame, and a pass finds in its
// own core's cache what the pass before wrote there (on a VM whose two vCPUs share no cache, lines
// written by the other core read 2.5x slower). Who takes a task never changes what it computes.
class TaskList {
  public:
    // both_ends false: every task from the front, in order (one worker: nothing to keep apart).
    explicit TaskList(int count, bool both_ends = true) : count_(count), both_ends_(both_ends) {}
    // The next task, or -1 when all `count` have been handed out.
    int take();

  private:
    std::atomic<int> taken_{0}, front_{0}, back_{0};
    int count_;
    bool both_ends_;
};

// Calls body(begin, end) over [0, count) in chunks of `grain`, handed out dynamically (a TaskList)
// to `threads` workers (oneTBB task_arena). The chunking depends only on count and grain, never on
// threads, and every body must write disjoint outputs, so results cannot depend on scheduling.
void parallel_chunks(int threads, int count, int grain, const std::function<void(int, int)>& body);

} // namespace ssao
