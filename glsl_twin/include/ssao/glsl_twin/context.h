// A headless OpenGL 4.3+ core context on EGL's Mesa surfaceless platform (no window system, no
// display server): what the GLSL twin renders with.
#pragma once

#include <memory>
#include <string>

namespace ssao::glsl {

struct ContextOptions {
    // The twin's figures are about llvmpipe; a context on anything else refuses to exist unless
    // this is cleared (ssao_gl render --any-renderer, for trying the shaders on a real GPU).
    bool require_llvmpipe = true;
};

// Sets LIBGL_ALWAYS_SOFTWARE=1 and GALLIUM_DRIVER=llvmpipe where they are unset (llvmpipe reads
// LP_NUM_THREADS when the context is created: set it before), creates the display and a core
// context and makes it current on the calling thread. One context per process at a time.
// Throws ssao::Error saying what is missing (platform, driver, GL version, renderer).
class GlContext {
  public:
    explicit GlContext(const ContextOptions& options = {});
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    const std::string& renderer() const { return renderer_; } // GL_RENDERER
    const std::string& version() const { return version_; }   // GL_VERSION
    bool is_llvmpipe() const;
    // The largest width/height the twin can render: the smallest of the viewport, texture and
    // render-buffer limits.
    int max_size() const { return max_size_; }

  private:
    struct Egl;
    std::unique_ptr<Egl> egl_;
    std::string renderer_, version_;
    int max_size_ = 0;
};

} // namespace ssao::glsl
