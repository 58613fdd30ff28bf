// A user's golden test with the in-memory API: render a scene with pinned parameters, require
// the same bits on two SIMD paths and thread counts, and the bits of the golden EXR files that the
// installed `ssao render` wrote (compared by the project hash, ssao::hash_plane).
#include <cstdio>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "ssao/ao/pipeline.h"
#include "ssao/scenes/scene.h"

namespace {

// A 1-channel float EXR (top row first) as a Plane (row 0 at the bottom).
bool read_plane(const std::string& path, ssao::FloatPlane& plane) {
    auto in = OIIO::ImageInput::open(path);
    if (!in || in->spec().nchannels != 1) return false;
    const int w = in->spec().width, h = in->spec().height;
    std::vector<float> pixels(size_t(w) * size_t(h));
    if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, pixels.data())) return false;
    plane = ssao::FloatPlane(w, h, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) plane.at(x, y) = pixels[size_t(h - 1 - y) * w + x];
    return true;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: consumer_render SCENE GOLDEN_PREFIX\n");
        return 2;
    }
    try {
        ssao::Scene scene = ssao::load_scene(argv[1]);
        scene.camera.width = 128;
        scene.camera.height = 72;
        ssao::SsaoParams p; // every field, the values of ball_args in CMakeLists.txt
        p.method = ssao::AoMethod::seed;
        p.sampling.samples = 16;
        p.occlusion.radius = 0.3f;
        p.occlusion.bias = 0.02f;
        p.occlusion.falloff_power = 1;
        p.sampling.noise_size = 4;
        p.sampling.seed = 1;
        p.sampling.hemisphere = true;
        p.blur.mode = ssao::BlurMode::box;
        p.blur.size = 4;
        p.blur.depth_tolerance = 0.05f;

        const ssao::Frame fast =
            ssao::render_frame(scene.mesh, scene.camera, p, ssao::SimdPath::automatic, 4);
        const ssao::Frame ref =
            ssao::render_frame(scene.mesh, scene.camera, p, ssao::SimdPath::scalar, 1);
        const ssao::FrameHashes h = ssao::hash_frame(fast);
        std::printf("%s, 4 threads: depth %s ao_raw %s ao %s\n", ssao::to_string(fast.path),
                    ssao::hash_hex(h.depth).c_str(), ssao::hash_hex(h.ao_raw).c_str(),
                    ssao::hash_hex(h.ao).c_str());
        int failures = 0;
        if (h != ssao::hash_frame(ref)) {
            std::printf("FAIL: scalar, 1 thread gives other bits\n");
            ++failures;
        }
        const struct {
            const char* name;
            const ssao::FloatPlane& plane;
        } buffers[] = {{"depth", fast.gbuffer.depth}, {"ao_raw", fast.ao_raw}, {"ao", fast.ao}};
        for (const auto& b : buffers) {
            const std::string file = std::string(argv[2]) + "." + b.name + ".exr";
            ssao::FloatPlane golden;
            if (!read_plane(file, golden)) {
                std::printf("FAIL: cannot read %s\n", file.c_str());
                ++failures;
            } else if (ssao::hash_plane(golden) != ssao::hash_plane(b.plane)) {
                std::printf("FAIL: %s differs from %s\n", b.name, file.c_str());
                ++failures;
            } else {
                std::printf("%s: the bits of %s\n", b.name, file.c_str());
            }
        }
        return failures ? 1 : 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "consumer_render: %s\n", e.what());
        return 1;
    }
}
