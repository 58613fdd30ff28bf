// The object behind ssao.Frame: a frame, the workspace that repeated renders into it reuse, and
// a flag that keeps two threads from rendering into it at once.
#pragma once

#include <atomic>

#include "ssao/ao/pipeline.h"

namespace ssao::python {

struct PyFrame {
    Frame frame;
    SsaoWorkspace workspace;
    int threads = 0;
    std::atomic<bool> busy{false};
};

} // namespace ssao::python
