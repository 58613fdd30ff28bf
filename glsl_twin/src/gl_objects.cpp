#include "gl_objects.h"

#include <cstdio>

#include "ssao/scenes/mesh.h"

namespace ssao::glsl {

void check_gl(const char* step) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) return;
    while (glGetError() != GL_NO_ERROR) {
    } // the flags are sticky: clear all for the next step
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%04x", unsigned(e));
    throw Error(std::string("GLSL twin: ") + step + ": GL error " + buf);
}

void delete_texture(GLuint name) {
    glDeleteTextures(1, &name);
}
void delete_buffer(GLuint name) {
    glDeleteBuffers(1, &name);
}
void delete_framebuffer(GLuint name) {
    glDeleteFramebuffers(1, &name);
}
void delete_vertex_array(GLuint name) {
    glDeleteVertexArrays(1, &name);
}
void delete_program(GLuint name) {
    glDeleteProgram(name);
}

Texture make_texture(GLenum internal_format, int width, int height, GLenum format, GLenum type,
                     const void* data, int row_length) {
    GLuint name = 0;
    glGenTextures(1, &name);
    Texture t(name);
    glBindTexture(GL_TEXTURE_2D, name);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    if (format == GL_DEPTH_COMPONENT) // sampled as a value, not as a shadow comparison
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, row_length);
    glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal_format), width, height, 0, format, type, data);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    check_gl("creating a texture");
    return t;
}

Framebuffer make_framebuffer(const std::vector<GLuint>& colour, GLuint depth, const char* what) {
    GLuint name = 0;
    glGenFramebuffers(1, &name);
    Framebuffer f(name);
    glBindFramebuffer(GL_FRAMEBUFFER, name);
    std::vector<GLenum> draw;
    for (size_t i = 0; i < colour.size(); ++i) {
        glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D,
                               colour[i], 0);
        draw.push_back(GLenum(GL_COLOR_ATTACHMENT0 + i));
    }
    if (depth) glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth, 0);
    glDrawBuffers(GLsizei(draw.size()), draw.data());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "0x%04x", unsigned(status));
        throw Error(std::string("GLSL twin: the ") + what + " framebuffer is incomplete (" + buf +
                    ")");
    }
    check_gl(what);
    return f;
}

std::string with_defines(const char* source, const std::vector<std::string>& defines) {
    const std::string s(source);
    const size_t eol = s.find('\n');
    if (s.rfind("#version", 0) != 0 || eol == std::string::npos)
        throw Error("GLSL twin: a shader does not start with a #version line");
    std::string out = s.substr(0, eol + 1);
    for (const std::string& d : defines) out += "#define " + d + "\n";
    out += "#line 2\n";
    out += s.substr(eol + 1);
    return out;
}

namespace {
std::string shader_log(GLuint shader) {
    GLint n = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &n);
    std::string log(size_t(n > 0 ? n : 1), '\0');
    glGetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
    return log.c_str();
}
std::string program_log(GLuint program) {
    GLint n = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &n);
    std::string log(size_t(n > 0 ? n : 1), '\0');
    glGetProgramInfoLog(program, GLsizei(log.size()), nullptr, log.data());
    return log.c_str();
}
} // namespace

Program build_program(const std::vector<ShaderSource>& stages) {
    Program program(glCreateProgram());
    std::vector<GLuint> shaders;
    std::string failure;
    for (const ShaderSource& s : stages) {
        const GLuint sh = glCreateShader(s.stage);
        const char* text = s.text.c_str();
        glShaderSource(sh, 1, &text, nullptr);
        glCompileShader(sh);
        GLint ok = GL_FALSE;
        glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
        shaders.push_back(sh);
        if (!ok) {
            failure = std::string("compiling ") + s.name + ":\n" + shader_log(sh);
            break;
        }
        glAttachShader(program.get(), sh);
    }
    if (failure.empty()) {
        glLinkProgram(program.get());
        GLint ok = GL_FALSE;
        glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
        if (!ok) {
            failure = "linking";
            for (const ShaderSource& s : stages) failure += std::string(" ") + s.name;
            failure += ":\n" + program_log(program.get());
        }
    }
    for (GLuint sh : shaders) glDeleteShader(sh); // attached ones live on with the program
    if (!failure.empty()) throw Error("GLSL twin: " + failure);
    check_gl("building a program");
    return program;
}

} // namespace ssao::glsl
