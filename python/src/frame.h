// The object behind ssao.Frame: a frame, the workspace that repeated renders into it reuse, and
// a flag that keeps two threads from using it at once while one runs without the GIL.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

#include "ssao/ao/pipeline.h"

namespace ssao::python {

struct PyFrame {
    Frame frame;
    SsaoWorkspace workspace;
    int threads = 0;
    std::atomic<bool> busy{false};
};

// Holds a frame's busy flag while its buffers are written or read without the GIL; throws
// std::runtime_error (RuntimeError), naming `what`, when another thread holds it.
class FrameUse {
  public:
    FrameUse(PyFrame& frame, const std::string& what) : frame_(frame) {
        if (frame_.busy.exchange(true))
            throw std::runtime_error(what + ": the frame is being rendered into");
    }
    ~FrameUse() { frame_.busy = false; }
    FrameUse(const FrameUse&) = delete;
    FrameUse& operator=(const FrameUse&) = delete;

  private:
    PyFrame& frame_;
};

} // namespace ssao::python
