// Owning handles for the few kinds of GL object the twin uses, and shader building. Every GL
// failure becomes an ssao::Error that names the step.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <epoxy/gl.h>

namespace ssao::glsl {

// Throws ssao::Error("GLSL twin: <step>: GL error 0x...") if glGetError reports anything.
void check_gl(const char* step);

// One GL name and the function that frees it; movable, not copyable.
template <void (*Delete)(GLuint)> class Handle {
  public:
    Handle() = default;
    explicit Handle(GLuint name) : name_(name) {}
    Handle(Handle&& o) noexcept : name_(std::exchange(o.name_, 0)) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) reset(std::exchange(o.name_, 0));
        return *this;
    }
    ~Handle() { reset(); }
    GLuint get() const { return name_; }
    void reset(GLuint name = 0) {
        if (name_) Delete(name_);
        name_ = name;
    }

  private:
    GLuint name_ = 0;
};

void delete_texture(GLuint name);
void delete_buffer(GLuint name);
void delete_framebuffer(GLuint name);
void delete_vertex_array(GLuint name);
void delete_program(GLuint name);

using Texture = Handle<delete_texture>;
using Buffer = Handle<delete_buffer>;
using Framebuffer = Handle<delete_framebuffer>;
using VertexArray = Handle<delete_vertex_array>;
using Program = Handle<delete_program>;

// A 2D texture of one level, nearest sampling, clamped to the edge (the shaders use texelFetch
// only, but an incomplete texture would read as zero). `data` may be null.
Texture make_texture(GLenum internal_format, int width, int height, GLenum format, GLenum type,
                     const void* data, int row_length = 0);

// A framebuffer with the given colour attachments (locations 0, 1, ...) and optional depth;
// throws unless it is complete.
Framebuffer make_framebuffer(const std::vector<GLuint>& colour, GLuint depth, const char* what);

// `source` with `defines` ("NAME VALUE" each) inserted after its #version line, a #line directive
// keeping the compiler's line numbers those of the file.
std::string with_defines(const char* source, const std::vector<std::string>& defines);

struct ShaderSource {
    GLenum stage;
    std::string text;
    const char* name; // the file in ssao/glsl, for error messages
};
// Compiles and links; throws with the info log on failure.
Program build_program(const std::vector<ShaderSource>& stages);

} // namespace ssao::glsl
