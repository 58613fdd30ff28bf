#include "ssao/glsl_twin/context.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include "ssao/scenes/mesh.h"

namespace ssao::glsl {

namespace {

bool has_extension(const char* list, const char* name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

std::string egl_error(const char* what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what, unsigned(eglGetError()));
    return buf;
}

} // namespace

struct GlContext::Egl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    ~Egl() {
        if (display == EGL_NO_DISPLAY) return;
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
        eglTerminate(display);
    }
};

GlContext::GlContext(const ContextOptions& options) : egl_(std::make_unique<Egl>()) {
    // Mesa picks its driver from these when the display is created; a value the user set wins.
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);

    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client, "EGL_EXT_platform_base") ||
        !has_extension(client, "EGL_MESA_platform_surfaceless"))
        throw Error(
            "GLSL twin: EGL has no Mesa surfaceless platform (EGL_MESA_platform_surfaceless); "
            "install libegl-mesa0 and libgl1-mesa-dri");
    egl_->display =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (egl_->display == EGL_NO_DISPLAY)
        throw Error("GLSL twin: " + egl_error("eglGetPlatformDisplayEXT"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(egl_->display, &major, &minor)) {
        egl_->display = EGL_NO_DISPLAY; // nothing to terminate
        throw Error("GLSL twin: " + egl_error("eglInitialize on the surfaceless platform") +
                    "; is libgl1-mesa-dri (swrast_dri.so) installed?");
    }
    // A context without a config and without surfaces: all rendering goes to our own FBOs.
    const char* ext = eglQueryString(egl_->display, EGL_EXTENSIONS);
    if (!has_extension(ext, "EGL_KHR_surfaceless_context") ||
        !has_extension(ext, "EGL_KHR_no_config_context"))
        throw Error("GLSL twin: the EGL display lacks EGL_KHR_surfaceless_context or "
                    "EGL_KHR_no_config_context");
    if (!eglBindAPI(EGL_OPENGL_API))
        throw Error("GLSL twin: " + egl_error("eglBindAPI(EGL_OPENGL_API)"));
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 4,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    egl_->context = eglCreateContext(egl_->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (egl_->context == EGL_NO_CONTEXT)
        throw Error("GLSL twin: " + egl_error("eglCreateContext (OpenGL 4.3 core)") +
                    "; the shaders need GLSL 4.30");
    if (!eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_->context))
        throw Error("GLSL twin: " + egl_error("eglMakeCurrent"));

    const auto str = [](GLenum name) {
        const GLubyte* s = glGetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    renderer_ = str(GL_RENDERER);
    version_ = str(GL_VERSION);
    if (options.require_llvmpipe && !is_llvmpipe())
        throw Error(
            "GLSL twin: the renderer is '" + renderer_ +
            "', not llvmpipe; its figures would not be the twin's (unset LIBGL_ALWAYS_SOFTWARE "
            "and GALLIUM_DRIVER, or set them to 1 and llvmpipe)");
    GLint viewport[2] = {0, 0}, texture = 0, renderbuffer = 0;
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &texture);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
    max_size_ = std::min({viewport[0], viewport[1], texture, renderbuffer});
}

GlContext::~GlContext() = default;

bool GlContext::is_llvmpipe() const {
    return renderer_.rfind("llvmpipe", 0) == 0;
}

} // namespace ssao::glsl
