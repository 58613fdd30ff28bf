// The benchmarks' heavy scene, built in code (no file): the level-8 icosphere (1,310,720
// triangles, smooth normals) filling most of a 1920x1080 frame, so that its front half covers
// about 0.7 million pixels with triangles of about one pixel each, and the back half is
// rasterized behind it (no culling, as in every other scene). It measures the per-triangle cost,
// which the shared meshes (at most 124k triangles) barely reach.
#pragma once

#include "ssao/scenes/builtin.h"
#include "ssao/scenes/scene.h"

namespace ssao::bench {

inline Scene heavy_scene(int width = 1920, int height = 1080) {
    Scene s;
    s.name = "icosphere8";
    s.mesh = icosphere(8); // radius 0.5 about the origin
    // At distance 1.1 the silhouette's half angle is asin(0.5 / 1.1) = 27 degrees: 88 % of the
    // 30-degree half field of view.
    s.camera.eye = {0.0f, 0.0f, 1.1f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 1.0f, 0.0f};
    s.camera.fovy_deg = 60.0f;
    s.camera.near = 0.1f;
    s.camera.far = 10.0f;
    s.camera.width = width;
    s.camera.height = height;
    return s;
}

} // namespace ssao::bench
