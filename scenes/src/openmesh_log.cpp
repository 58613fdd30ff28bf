#include "openmesh_log.h"

#include <OpenMesh/Core/System/omstream.hh>

namespace ssao::detail {

namespace {

OpenMesh::mostream& om_stream(int i) {
    return i == 0 ? omerr() : i == 1 ? omlog() : omout();
}

std::mutex& capture_mutex() {
    static std::mutex m;
    return m;
}

} // namespace

int OpenMeshLogCapture::Sink::overflow(int c) {
    if (c != traits_type::eof()) text += static_cast<char>(c);
    return traits_type::not_eof(c);
}

std::streamsize OpenMeshLogCapture::Sink::xsputn(const char* s, std::streamsize n) {
    text.append(s, static_cast<size_t>(n));
    return n;
}

OpenMeshLogCapture::OpenMeshLogCapture() : lock_(capture_mutex()) {
    for (int i = 0; i < 3; ++i) {
        om_stream(i).flush(); // partial lines from before belong to the old buffer
        previous_[i] = om_stream(i).rdbuf(&sink_);
    }
}

OpenMeshLogCapture::~OpenMeshLogCapture() {
    for (int i = 0; i < 3; ++i) om_stream(i).rdbuf(previous_[i]);
}

} // namespace ssao::detail
