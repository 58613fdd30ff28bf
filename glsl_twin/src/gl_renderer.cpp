#include "ssao/glsl_twin/gl_renderer.h"

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "gl_objects.h"
#include "shader_sources.h"
#include "ssao/ao/sampling.h"

namespace ssao::glsl {

namespace {

void validate_for_twin(const SsaoParams& params) {
    validate(params);
}

// The horizon method's surface pyramid as run_horizon_method lays it out in one texture: level 0
// in rows 0 .. H - 1, the height padded to a multiple of 2^kMaxLod rows, level l (texels of 2^l
// pixels) from row 2 H' - 2 H' / 2^l.
constexpr int kMaxLod = 5;
int padded_rows(int h) {
    const int block = 1 << kMaxLod;
    return (h + block - 1) / block * block;
}
int level_base_row(int h, int level) {
    return 2 * padded_rows(h) - ((2 * padded_rows(h)) >> level);
}

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// The render targets of one image size.
struct Targets {
    int width = 0, height = 0;
    Texture depth, normal, prim_id, surface, pyramid, ao_raw, ao_tmp, ao;
    Framebuffer gbuffer, surface_fb, pyramid_fb, ao_raw_fb, ao_tmp_fb, ao_fb;
};

// What the SSAO and blur passes read and write, whoever produced their input.
struct PassIo {
    GLuint depth = 0, normal = 0; // G-buffer textures
    int width = 0, height = 0;
};

void set_uniform(GLuint program, const char* name, float v) {
    glProgramUniform1f(program, glGetUniformLocation(program, name), v);
}
void set_uniform(GLuint program, const char* name, int v) {
    glProgramUniform1i(program, glGetUniformLocation(program, name), v);
}
void set_uniform(GLuint program, const char* name, uint32_t v) {
    glProgramUniform1ui(program, glGetUniformLocation(program, name), v);
}
void set_uniform(GLuint program, const char* name, const glm::mat4& m) {
    glProgramUniformMatrix4fv(program, glGetUniformLocation(program, name), 1, GL_FALSE, &m[0][0]);
}

void bind_texture(int unit, GLuint texture) {
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
    glBindTexture(GL_TEXTURE_2D, texture);
}

// Reads one single-channel attachment straight into a plane (GL_PACK_ROW_LENGTH = its stride);
// glReadPixels' first row is the bottom one, as is the plane's.
template <class T>
void read_plane(GLuint framebuffer, GLenum attachment, GLenum format, GLenum type, Plane<T>& out) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    if (attachment != GL_DEPTH_ATTACHMENT) glReadBuffer(attachment);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ROW_LENGTH, GLint(out.stride()));
    glReadPixels(0, 0, out.width(), out.height(), format, type, out.data());
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    check_gl("reading back a render target");
}

} // namespace

struct GlRenderer::State {
    int max_size = 0;
    Program gbuffer_smooth, gbuffer_flat, horizon_surface, horizon_pyramid, horizon, blur,
        blur_plane;
    std::map<int, Program> ssao; // by sample count: SSAO_SAMPLES sizes the kernel block
    VertexArray mesh_vao, empty_vao;
    Buffer positions, normals, indices;
    GLsizei index_count = 0;
    bool flat = false, has_mesh = false;
    Targets t;
    Buffer kernel;
    Texture noise;

    GLuint ssao_program(int samples) {
        auto it = ssao.find(samples);
        if (it != ssao.end()) return it->second.get();
        Program p = build_program(
            {{GL_VERTEX_SHADER, shaders::fullscreen_vert, "fullscreen.vert"},
             {GL_FRAGMENT_SHADER,
              with_defines(shaders::ssao_frag, {"SSAO_SAMPLES " + std::to_string(samples)}),
              "ssao.frag"}});
        const GLuint name = p.get();
        ssao.emplace(samples, std::move(p));
        return name;
    }

    void ensure_targets(int w, int h) {
        if (t.width == w && t.height == h) return;
        t = Targets{};
        t.depth = make_texture(GL_DEPTH_COMPONENT32F, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
        t.normal = make_texture(GL_RGBA32F, w, h, GL_RGBA, GL_FLOAT, nullptr);
        t.prim_id = make_texture(GL_R32UI, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, nullptr);
        // The surface texture holds the pyramid's rows above level 0; the pyramid target one
        // level at a time (level 1 is the largest).
        t.surface =
            make_texture(GL_RGBA32F, w, level_base_row(h, kMaxLod + 1), GL_RGBA, GL_FLOAT, nullptr);
        t.pyramid =
            make_texture(GL_RGBA32F, (w + 1) / 2, padded_rows(h) / 2, GL_RGBA, GL_FLOAT, nullptr);
        t.ao_raw = make_texture(GL_R32F, w, h, GL_RED, GL_FLOAT, nullptr);
        t.ao_tmp = make_texture(GL_R32F, w, h, GL_RED, GL_FLOAT, nullptr);
        t.ao = make_texture(GL_R32F, w, h, GL_RED, GL_FLOAT, nullptr);
        t.gbuffer = make_framebuffer({t.normal.get(), t.prim_id.get()}, t.depth.get(), "G-buffer");
        t.surface_fb = make_framebuffer({t.surface.get()}, 0, "horizon surface");
        t.pyramid_fb = make_framebuffer({t.pyramid.get()}, 0, "surface pyramid level");
        t.ao_raw_fb = make_framebuffer({t.ao_raw.get()}, 0, "raw AO");
        t.ao_tmp_fb = make_framebuffer({t.ao_tmp.get()}, 0, "blur temporary");
        t.ao_fb = make_framebuffer({t.ao.get()}, 0, "blurred AO");
        t.width = w;
        t.height = h;
    }

    void check_size(int w, int h) const {
        if (w < 1 || h < 1 || w > max_size || h > max_size ||
            level_base_row(h, kMaxLod + 1) > max_size)
            throw Error("GLSL twin: image size " + std::to_string(w) + "x" + std::to_string(h) +
                        " outside 1.." + std::to_string(max_size) + " per side (this GL's limit)");
    }

    // Kernel and noise from our C++, so both sides use the same numbers.
    void upload_sampling(const SsaoParams& params) {
        const std::vector<glm::vec3> k = make_sample_kernel(
            params.sampling.samples, params.sampling.hemisphere, params.sampling.seed);
        std::vector<glm::vec4> block; // std140: a vec4 per array element
        for (const glm::vec3& v : k) block.emplace_back(v, 0.0f);
        GLuint name = 0;
        glGenBuffers(1, &name);
        kernel.reset(name);
        glBindBuffer(GL_UNIFORM_BUFFER, name);
        glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(block.size() * sizeof(glm::vec4)), block.data(),
                     GL_STATIC_DRAW);
        const std::vector<glm::vec3> n = make_noise_texture(
            params.sampling.noise_size, params.sampling.hemisphere, params.sampling.seed);
        std::vector<glm::vec4> texels; // row-major, row 0 at the bottom: glTexImage2D's order
        for (const glm::vec3& v : n) texels.emplace_back(v, 0.0f);
        noise = make_texture(GL_RGBA32F, params.sampling.noise_size, params.sampling.noise_size,
                             GL_RGBA, GL_FLOAT, texels.data());
        check_gl("uploading the kernel and noise");
    }

    void gbuffer_pass(const glm::mat4& view, const glm::mat4& projection) {
        const GLuint program = flat ? gbuffer_flat.get() : gbuffer_smooth.get();
        set_uniform(program, "u_view", view);
        set_uniform(program, "u_projection", projection);
        glBindFramebuffer(GL_FRAMEBUFFER, t.gbuffer.get());
        glViewport(0, 0, t.width, t.height);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDepthRange(0.0, 1.0);
        glDisable(GL_CULL_FACE); // both sides of a surface are rendered, as in ssao::rasterize
        glDisable(GL_BLEND);
        const GLfloat zero[4] = {0, 0, 0, 0}, one = 1.0f;
        const GLuint none[4] = {kNoPrimitive, kNoPrimitive, kNoPrimitive, kNoPrimitive};
        glClearBufferfv(GL_COLOR, 0, zero);
        glClearBufferuiv(GL_COLOR, 1, none);
        glClearBufferfv(GL_DEPTH, 0, &one);
        glUseProgram(program);
        glBindVertexArray(mesh_vao.get());
        // One draw call: gl_PrimitiveID is then the triangle's index in the mesh.
        glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
        check_gl("G-buffer pass");
    }

    void fullscreen(GLuint program, GLuint framebuffer, int w, int h) {
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        glViewport(0, 0, w, h);
        glDisable(GL_DEPTH_TEST);
        glUseProgram(program);
        glBindVertexArray(empty_vao.get());
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }

    void ssao_pass(const PassIo& in, const Projection& p, const SsaoParams& params) {
        const GLuint program = ssao_program(params.sampling.samples);
        set_uniform(program, "u_p00", p.p00);
        set_uniform(program, "u_p11", p.p11);
        set_uniform(program, "u_inv_p00", p.inv_p00);
        set_uniform(program, "u_inv_p11", p.inv_p11);
        set_uniform(program, "u_inv_p32", p.inv_p32);
        set_uniform(program, "u_p22_over_p32", p.p22_over_p32);
        // The derived values exactly as compute_ao derives them (float arithmetic on the host).
        set_uniform(program, "u_radius", params.occlusion.radius);
        set_uniform(program, "u_inv_radius", 1.0f / params.occlusion.radius);
        set_uniform(program, "u_bias_eye", params.occlusion.bias * params.occlusion.radius);
        glProgramUniform2f(program, glGetUniformLocation(program, "u_two_over_size"),
                           2.0f / float(in.width), 2.0f / float(in.height));
        set_uniform(program, "u_falloff_power", params.occlusion.falloff_power);
        set_uniform(program, "u_noise_size", params.sampling.noise_size);
        set_uniform(program, "u_hemisphere", params.sampling.hemisphere ? 1 : 0);
        bind_texture(0, in.depth);
        bind_texture(1, in.normal);
        bind_texture(2, noise.get());
        glBindBufferBase(GL_UNIFORM_BUFFER, 0, kernel.get());
        fullscreen(program, t.ao_raw_fb.get(), in.width, in.height);
        check_gl("SSAO pass");
    }

    // Each pixel's screen-space plane (rd, slope_x, slope_y) into t.surface's first H rows; with
    // `clear`, every other row of it (the pyramid's padding) is background first.
    void surface_pass(const PassIo& in, const Projection& p, bool clear) {
        const GLuint surface = horizon_surface.get();
        set_uniform(surface, "u_inv_p32", p.inv_p32);
        set_uniform(surface, "u_p22_over_p32", p.p22_over_p32);
        if (clear) {
            const GLfloat zero[4] = {0, 0, 0, 0};
            glBindFramebuffer(GL_FRAMEBUFFER, t.surface_fb.get());
            glClearBufferfv(GL_COLOR, 0, zero);
        }
        bind_texture(0, in.depth);
        fullscreen(surface, t.surface_fb.get(), in.width, in.height);
        check_gl("horizon surface pass");
    }

    // Levels 1 .. kMaxLod of the pyramid, each rendered into t.pyramid from the level below and
    // copied into its rows of t.surface. All levels: a level no step reaches is never read, so
    // the result is that of run_horizon_method, which builds only the levels reached.
    void pyramid_passes(const PassIo& in) {
        const GLuint program = horizon_pyramid.get();
        for (int level = 1; level <= kMaxLod; ++level) {
            const int child = level - 1;
            set_uniform(program, "u_child_base", level_base_row(in.height, child));
            glProgramUniform2i(program, glGetUniformLocation(program, "u_child_size"),
                               (in.width + (1 << child) - 1) >> child,
                               (in.height + (1 << child) - 1) >> child);
            set_uniform(program, "u_half_child", float(1 << child) * 0.5f);
            const int w = (in.width + (1 << level) - 1) >> level;
            const int h = padded_rows(in.height) >> level;
            bind_texture(0, t.surface.get());
            fullscreen(program, t.pyramid_fb.get(), w, h);
            glCopyImageSubData(t.pyramid.get(), GL_TEXTURE_2D, 0, 0, 0, 0, t.surface.get(),
                               GL_TEXTURE_2D, 0, 0, level_base_row(in.height, level), 0, w, h, 1);
        }
        check_gl("surface pyramid passes");
    }

    // The horizon method: the surface pre-pass into t.surface (and its pyramid with coarse
    // fetches), then the AO pass reading it. The uniforms are run_horizon_method's HorizonJob
    // fields, derived in float on the host as there.
    void horizon_passes(const PassIo& in, const Projection& p, const SsaoParams& params) {
        if (params.horizon.resolution != 1)
            throw Error("GLSL twin: horizon_resolution " +
                        std::to_string(params.horizon.resolution) +
                        " has no shader (the twin marches every pixel: 1 only)");
        const bool coarse = params.horizon.lod_pixels > 0.0f;
        surface_pass(in, p, coarse);
        if (coarse) pyramid_passes(in);

        const GLuint program = horizon.get();
        const OcclusionParams& op = params.occlusion;
        const HorizonSampling& hp = params.horizon;
        const float w = float(in.width), h = float(in.height);
        set_uniform(program, "u_inv_p00", p.inv_p00);
        set_uniform(program, "u_inv_p11", p.inv_p11);
        set_uniform(program, "u_inv_p32", p.inv_p32);
        set_uniform(program, "u_p22_over_p32", p.p22_over_p32);
        glProgramUniform2f(program, glGetUniformLocation(program, "u_half_size_p"),
                           w * p.p00 * 0.5f, h * p.p11 * 0.5f);
        glProgramUniform2f(program, glGetUniformLocation(program, "u_two_over_size"), 2.0f / w,
                           2.0f / h);
        set_uniform(program, "u_radius", op.radius);
        set_uniform(program, "u_inv_radius", 1.0f / op.radius);
        set_uniform(program, "u_bias_eye", op.bias * op.radius);
        set_uniform(program, "u_thickness_eye", hp.thickness * op.radius);
        set_uniform(program, "u_falloff_power", op.falloff_power);
        set_uniform(program, "u_slices", hp.slices);
        set_uniform(program, "u_steps", hp.steps);
        set_uniform(program, "u_inv_steps", 1.0f / float(hp.steps));
        set_uniform(program, "u_quadratic_spacing", hp.spacing_power == 2 ? 1 : 0);
        set_uniform(program, "u_seed", uint32_t(hp.seed) ^ uint32_t(hp.seed >> 32));
        glProgramUniform2i(program, glGetUniformLocation(program, "u_size"), in.width, in.height);
        set_uniform(program, "u_lod_levels", coarse ? kMaxLod : 0);
        set_uniform(program, "u_inv_lod_pixels", coarse ? 1.0f / hp.lod_pixels : 0.0f);
        float base_rows[kMaxLod + 1];
        for (int l = 0; l <= kMaxLod; ++l) base_rows[l] = float(level_base_row(in.height, l));
        glProgramUniform1fv(program, glGetUniformLocation(program, "u_lod_base_row"), kMaxLod + 1,
                            base_rows);
        bind_texture(0, in.depth);
        bind_texture(1, t.surface.get());
        fullscreen(program, t.ao_raw_fb.get(), in.width, in.height);
        check_gl("horizon pass");
    }

    // The raw AO of params.method into t.ao_raw.
    void ao_passes(const PassIo& in, const Projection& p, const SsaoParams& params) {
        switch (params.method) {
        case AoMethod::seed:
            ssao_pass(in, p, params);
            return;
        case AoMethod::horizon:
            horizon_passes(in, p, params);
            return;
        }
        throw Error("GLSL twin: unknown AO method");
    }

    // Horizontal then vertical, from `ao_in` into t.ao (through t.ao_tmp).
    void blur_passes(GLuint ao_in, const PassIo& in, const Projection& p,
                     const SsaoParams& params) {
        // The footprint of blur_ao: even sizes take one more tap on the negative side.
        const int size = blur_footprint(params);
        const int lo = -(size / 2), hi = lo + size - 1;
        if (params.blur.mode == BlurMode::plane) { // one pass, on the planes of the surface pass
            surface_pass(in, p, false);
            const GLuint plane = blur_plane.get();
            set_uniform(plane, "u_lo", lo);
            set_uniform(plane, "u_hi", hi);
            set_uniform(plane, "u_tolerance", params.blur.plane_tolerance);
            glProgramUniform2i(plane, glGetUniformLocation(plane, "u_size"), in.width, in.height);
            bind_texture(0, ao_in);
            bind_texture(1, t.surface.get());
            fullscreen(plane, t.ao_fb.get(), in.width, in.height);
            check_gl("plane blur pass");
            return;
        }
        const GLuint program = blur.get();
        set_uniform(program, "u_lo", lo);
        set_uniform(program, "u_hi", hi);
        set_uniform(program, "u_depth_aware", params.blur.mode == BlurMode::depth ? 1 : 0);
        set_uniform(program, "u_tolerance", params.blur.depth_tolerance);
        set_uniform(program, "u_inv_p32", p.inv_p32);
        set_uniform(program, "u_p22_over_p32", p.p22_over_p32);
        const GLint axis = glGetUniformLocation(program, "u_axis");
        bind_texture(1, in.depth);
        glProgramUniform2i(program, axis, 1, 0);
        bind_texture(0, ao_in);
        fullscreen(program, t.ao_tmp_fb.get(), in.width, in.height);
        glProgramUniform2i(program, axis, 0, 1);
        bind_texture(0, t.ao_tmp.get());
        fullscreen(program, t.ao_fb.get(), in.width, in.height);
        check_gl("blur passes");
    }

    Projection prepare(const Camera& camera, const SsaoParams& params, glm::mat4& view,
                       glm::mat4& projection) {
        validate_camera(camera);
        validate_for_twin(params);
        if (!has_mesh) throw Error("GLSL twin: render before set_mesh");
        check_size(camera.width, camera.height);
        view = view_matrix(camera);
        projection = projection_matrix(camera);
        const Projection p = make_projection(projection);
        ensure_targets(camera.width, camera.height);
        if (params.method == AoMethod::seed) {
            upload_sampling(params);
            ssao_program(params.sampling.samples); // compiled outside the timed passes
        }
        return p;
    }

    GlTimings run(const glm::mat4& view, const glm::mat4& projection, const Projection& p,
                  const SsaoParams& params) {
        const PassIo io{t.depth.get(), t.normal.get(), t.width, t.height};
        GlTimings ms;
        glFinish();
        const double t0 = now_ms();
        gbuffer_pass(view, projection);
        glFinish();
        const double t1 = now_ms();
        ao_passes(io, p, params);
        glFinish();
        const double t2 = now_ms();
        if (params.blur.mode != BlurMode::none) blur_passes(t.ao_raw.get(), io, p, params);
        glFinish();
        const double t3 = now_ms();
        ms.gbuffer_ms = t1 - t0;
        ms.ssao_ms = t2 - t1;
        ms.blur_ms = t3 - t2;
        return ms;
    }

    // Our G-buffer as textures of the twin's formats.
    void upload_gbuffer(const GBuffer& g, Texture& depth, Texture& normal) {
        const int w = g.width(), h = g.height();
        check_size(w, h);
        for (const FloatPlane* c : {&g.nx, &g.ny, &g.nz})
            if (c->width() != w || c->height() != h)
                throw Error("GLSL twin: normal planes do not match the depth plane's size");
        depth = make_texture(GL_DEPTH_COMPONENT32F, w, h, GL_DEPTH_COMPONENT, GL_FLOAT,
                             g.depth.data(), int(g.depth.stride()));
        std::vector<float> rgba(size_t(w) * size_t(h) * 4);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                float* px = &rgba[(size_t(y) * size_t(w) + size_t(x)) * 4];
                px[0] = g.nx.at(x, y);
                px[1] = g.ny.at(x, y);
                px[2] = g.nz.at(x, y);
                px[3] = 0.0f;
            }
        normal = make_texture(GL_RGBA32F, w, h, GL_RGBA, GL_FLOAT, rgba.data());
    }
};

GlRenderer::GlRenderer(const GlContext& context) : s_(std::make_unique<State>()) {
    s_->max_size = context.max_size();
    s_->gbuffer_smooth =
        build_program({{GL_VERTEX_SHADER, shaders::gbuffer_vert, "gbuffer.vert"},
                       {GL_FRAGMENT_SHADER, shaders::gbuffer_frag, "gbuffer.frag"}});
    s_->gbuffer_flat = build_program(
        {{GL_VERTEX_SHADER, shaders::gbuffer_vert, "gbuffer.vert"},
         {GL_GEOMETRY_SHADER, shaders::gbuffer_flat_geom, "gbuffer_flat.geom"},
         {GL_FRAGMENT_SHADER, with_defines(shaders::gbuffer_frag, {"SSAO_FLAT_NORMALS 1"}),
          "gbuffer.frag"}});
    s_->horizon_surface = build_program(
        {{GL_VERTEX_SHADER, shaders::fullscreen_vert, "fullscreen.vert"},
         {GL_FRAGMENT_SHADER, shaders::horizon_surface_frag, "horizon_surface.frag"}});
    s_->horizon_pyramid = build_program(
        {{GL_VERTEX_SHADER, shaders::fullscreen_vert, "fullscreen.vert"},
         {GL_FRAGMENT_SHADER, shaders::horizon_pyramid_frag, "horizon_pyramid.frag"}});
    s_->horizon = build_program({{GL_VERTEX_SHADER, shaders::fullscreen_vert, "fullscreen.vert"},
                                 {GL_FRAGMENT_SHADER, shaders::horizon_frag, "horizon.frag"}});
    s_->blur_plane =
        build_program({{GL_VERTEX_SHADER, shaders::fullscreen_vert, "fullscreen.vert"},
                       {GL_FRAGMENT_SHADER, shaders::blur_plane_frag, "blur_plane.frag"}});
    s_->blur = build_program({{GL_VERTEX_SHADER, shaders::fullscreen_vert, "fullscreen.vert"},
                              {GL_FRAGMENT_SHADER, shaders::blur_frag, "blur.frag"}});
    GLuint vao[2] = {0, 0};
    glGenVertexArrays(2, vao);
    s_->mesh_vao.reset(vao[0]);
    s_->empty_vao.reset(vao[1]); // core profile: a draw needs a bound VAO even without attributes
    glDisable(GL_DITHER);
    check_gl("creating the renderer");
}

GlRenderer::~GlRenderer() = default;

void GlRenderer::set_mesh(const Mesh& mesh) {
    // The same checks, in the same words, as ssao::rasterize.
    if (mesh.indices.size() % 3 != 0)
        throw Error("GLSL twin: index count " + std::to_string(mesh.indices.size()) +
                    " is not a multiple of 3");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        throw Error("GLSL twin: " + std::to_string(mesh.normals.size()) + " normals for " +
                    std::to_string(mesh.positions.size()) + " positions");
    for (size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= mesh.positions.size())
            throw Error("GLSL twin: triangle " + std::to_string(i / 3) + " uses vertex " +
                        std::to_string(mesh.indices[i]) + " of " +
                        std::to_string(mesh.positions.size()));
    if (mesh.indices.size() > size_t(INT32_MAX))
        throw Error("GLSL twin: more indices than one GL draw call takes");
    State& s = *s_;
    s.has_mesh = false;
    auto upload = [](GLenum target, Buffer& b, const void* data, size_t bytes) {
        GLuint name = 0;
        glGenBuffers(1, &name);
        b.reset(name);
        glBindBuffer(target, name);
        glBufferData(target, GLsizeiptr(bytes), bytes ? data : nullptr, GL_STATIC_DRAW);
    };
    glBindVertexArray(s.mesh_vao.get());
    upload(GL_ARRAY_BUFFER, s.positions, mesh.positions.data(),
           mesh.positions.size() * sizeof(glm::vec3));
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glEnableVertexAttribArray(0);
    s.flat = mesh.normals.empty();
    if (!s.flat) {
        upload(GL_ARRAY_BUFFER, s.normals, mesh.normals.data(),
               mesh.normals.size() * sizeof(glm::vec3));
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
        glEnableVertexAttribArray(1);
    } else {
        glDisableVertexAttribArray(1);
        s.normals.reset();
    }
    // The element buffer binding is part of the VAO's state.
    upload(GL_ELEMENT_ARRAY_BUFFER, s.indices, mesh.indices.data(),
           mesh.indices.size() * sizeof(uint32_t));
    glBindVertexArray(0);
    s.index_count = GLsizei(mesh.indices.size());
    check_gl("uploading the mesh");
    s.has_mesh = true;
}

GlFrame GlRenderer::render(const Camera& camera, const SsaoParams& params) {
    State& s = *s_;
    glm::mat4 view, projection;
    const Projection p = s.prepare(camera, params, view, projection);
    GlFrame f;
    f.ms = s.run(view, projection, p, params);
    const int w = s.t.width, h = s.t.height;
    f.gbuffer.depth = FloatPlane(w, h);
    f.gbuffer.prim_id = Plane<uint32_t>(w, h);
    f.ao_raw = FloatPlane(w, h);
    f.ao = FloatPlane(w, h);
    read_plane(s.t.gbuffer.get(), GL_DEPTH_ATTACHMENT, GL_DEPTH_COMPONENT, GL_FLOAT,
               f.gbuffer.depth);
    read_plane(s.t.gbuffer.get(), GL_COLOR_ATTACHMENT1, GL_RED_INTEGER, GL_UNSIGNED_INT,
               f.gbuffer.prim_id);
    read_plane(s.t.ao_raw_fb.get(), GL_COLOR_ATTACHMENT0, GL_RED, GL_FLOAT, f.ao_raw);
    if (params.blur.mode != BlurMode::none)
        read_plane(s.t.ao_fb.get(), GL_COLOR_ATTACHMENT0, GL_RED, GL_FLOAT, f.ao);
    else
        for (int y = 0; y < h; ++y)
            std::memcpy(f.ao.row(y), f.ao_raw.row(y), sizeof(float) * size_t(w));
    // Normals come back interleaved; the G-buffer holds them as planes.
    std::vector<float> rgba(size_t(w) * size_t(h) * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, s.t.gbuffer.get());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
    check_gl("reading back the normals");
    f.gbuffer.nx = FloatPlane(w, h);
    f.gbuffer.ny = FloatPlane(w, h);
    f.gbuffer.nz = FloatPlane(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float* px = &rgba[(size_t(y) * size_t(w) + size_t(x)) * 4];
            f.gbuffer.nx.at(x, y) = px[0];
            f.gbuffer.ny.at(x, y) = px[1];
            f.gbuffer.nz.at(x, y) = px[2];
        }
    return f;
}

GlTimings GlRenderer::render_timed(const Camera& camera, const SsaoParams& params) {
    glm::mat4 view, projection;
    const Projection p = s_->prepare(camera, params, view, projection);
    return s_->run(view, projection, p, params);
}

FloatPlane GlRenderer::compute_ao(const GBuffer& g, const Projection& p, const SsaoParams& params) {
    State& s = *s_;
    validate_for_twin(params);
    Texture depth, normal;
    s.upload_gbuffer(g, depth, normal);
    s.ensure_targets(g.width(), g.height());
    if (params.method == AoMethod::seed) s.upload_sampling(params);
    s.ao_passes({depth.get(), normal.get(), g.width(), g.height()}, p, params);
    FloatPlane out(g.width(), g.height());
    read_plane(s.t.ao_raw_fb.get(), GL_COLOR_ATTACHMENT0, GL_RED, GL_FLOAT, out);
    return out;
}

FloatPlane GlRenderer::blur_ao(const FloatPlane& ao, const GBuffer& g, const Projection& p,
                               const SsaoParams& params) {
    State& s = *s_;
    validate_for_twin(params);
    if (ao.width() != g.width() || ao.height() != g.height())
        throw Error("GLSL twin: blur_ao: AO and G-buffer sizes differ");
    Texture depth, normal;
    s.upload_gbuffer(g, depth, normal);
    s.ensure_targets(g.width(), g.height());
    FloatPlane out(g.width(), g.height());
    if (params.blur.mode == BlurMode::none) {
        for (int y = 0; y < g.height(); ++y)
            std::memcpy(out.row(y), ao.row(y), sizeof(float) * size_t(g.width()));
        return out;
    }
    const Texture in =
        make_texture(GL_R32F, g.width(), g.height(), GL_RED, GL_FLOAT, ao.data(), int(ao.stride()));
    s.blur_passes(in.get(), {depth.get(), normal.get(), g.width(), g.height()}, p, params);
    read_plane(s.t.ao_fb.get(), GL_COLOR_ATTACHMENT0, GL_RED, GL_FLOAT, out);
    return out;
}

} // namespace ssao::glsl
