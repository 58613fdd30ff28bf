// `ssao_gl render`: one scene through the GLSL shaders, with the options of `ssao render`.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "gl_options.h"
#include "ssao/glsl_twin/gl_renderer.h"
#include "ssao/options/cli.h"
#include "ssao/tool/image_io.h"

namespace ssao::glsl::cli {

namespace {

struct RenderOptions {
    std::string file, out;
    int repeat = 1;
    bool any_renderer = false;
    FrameOptions frame;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The command line; false when --help was given.
bool parse(int argc, char** argv, RenderOptions& o) {
    CLI::App app("Renders FILE (.view or .scene) with the shaders of ssao/glsl on llvmpipe and "
                 "writes PREFIX.gl.depth.exr, PREFIX.gl.normal.exr, PREFIX.gl.ao_raw.exr, "
                 "PREFIX.gl.ao.exr and PREFIX.gl.ao.png: the same frame as 'ssao render FILE' "
                 "with the same options.",
                 "ssao_gl render");
    options::configure(app);
    app.add_option("FILE", o.file, "the .view or .scene file")->type_name("");
    app.add_option("--out", o.out, "output prefix (default: FILE's stem, in the current folder)")
        ->type_name("PREFIX");
    options::add_number(app, "--repeat", o.repeat, options::Bounds<int>{1, 100000}, "K",
                        "render K times, print the median time of each pass",
                        options::number_text(o.repeat));
    app.add_flag("--any-renderer", o.any_renderer,
                 "run on whatever GL the system gives (a real GPU: set LIBGL_ALWAYS_SOFTWARE=0); "
                 "without it, anything but llvmpipe is refused");
    add_frame_options(app, o.frame);
    if (!options::parse(app, argc, argv)) return false;
    if (o.file.empty()) throw Error("render: no FILE given (try ssao_gl render --help)");
    return true;
}

} // namespace

int render_command(int argc, char** argv) {
    RenderOptions o;
    if (!parse(argc, argv, o)) return 0;
    const Scene scene = load_scene(o.file);
    const Camera camera = frame_camera(scene, o.frame);
    const SsaoParams params = frame_params(scene, o.frame);
    ContextOptions co;
    co.require_llvmpipe = !o.any_renderer;
    GlContext context(co);
    std::printf("GL_RENDERER: %s (GL %s)\n", context.renderer().c_str(), context.version().c_str());
    GlRenderer renderer(context);
    renderer.set_mesh(scene.mesh);
    std::vector<double> g, s, b, t;
    GlFrame f;
    for (int r = 0; r < o.repeat; ++r) {
        f = renderer.render(camera, params);
        g.push_back(f.ms.gbuffer_ms);
        s.push_back(f.ms.ssao_ms);
        b.push_back(f.ms.blur_ms);
        t.push_back(f.ms.total());
    }
    const std::string prefix = (o.out.empty() ? scene.name : o.out) + ".gl";
    const FloatPlane* depth[1] = {&f.gbuffer.depth};
    const FloatPlane* normal[3] = {&f.gbuffer.nx, &f.gbuffer.ny, &f.gbuffer.nz};
    const FloatPlane* ao_raw[1] = {&f.ao_raw};
    const FloatPlane* ao[1] = {&f.ao};
    io::write_exr(prefix + ".depth.exr", depth, 1);
    io::write_exr(prefix + ".normal.exr", normal, 3);
    io::write_exr(prefix + ".ao_raw.exr", ao_raw, 1);
    io::write_exr(prefix + ".ao.exr", ao, 1);
    io::write_png_grey(prefix + ".ao.png", f.ao);
    std::printf("%s: %dx%d, %zu triangles, method %s, radius %g, blur %s\n", o.file.c_str(),
                camera.width, camera.height, scene.mesh.triangle_count(),
                sampling_text(params).c_str(), params.occlusion.radius,
                to_string(params.blur.mode));
    std::printf(
        "median of %d (first run includes shader compilation): G-buffer %.2f ms, AO %.2f ms, "
        "blur %.2f ms, total %.2f ms\n",
        o.repeat, median(g), median(s), median(b), median(t));
    std::printf("wrote %s.{depth,normal,ao_raw,ao}.exr and %s.ao.png\n", prefix.c_str(),
                prefix.c_str());
    return 0;
}

} // namespace ssao::glsl::cli
