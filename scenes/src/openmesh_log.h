// Captures OpenMesh's process-wide log streams (omerr, omlog, omout) for one scope.
#pragma once

#include <mutex>
#include <streambuf>
#include <string>

namespace ssao::detail {

// Swaps each stream's buffer for one that appends to a string, and back afterwards. (Not
// mostream::connect/disconnect: OpenMesh's disconnect never frees its target.) The streams are
// global, so captures are serialized by a process-wide mutex.
class OpenMeshLogCapture {
  public:
    OpenMeshLogCapture();
    ~OpenMeshLogCapture();
    OpenMeshLogCapture(const OpenMeshLogCapture&) = delete;
    OpenMeshLogCapture& operator=(const OpenMeshLogCapture&) = delete;
    const std::string& text() const { return sink_.text; }

  private:
    struct Sink : std::streambuf {
        std::string text;
        int overflow(int c) override;
        std::streamsize xsputn(const char* s, std::streamsize n) override;
    };
    std::unique_lock<std::mutex> lock_;
    Sink sink_;
    std::streambuf* previous_[3] = {};
};

} // namespace ssao::detail
