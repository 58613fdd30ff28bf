// The shaders of ssao/glsl, embedded by embed_shaders.cmake at build time.
#pragma once

namespace ssao::glsl::shaders {
extern const char* const gbuffer_vert;
extern const char* const gbuffer_flat_geom;
extern const char* const gbuffer_frag;
extern const char* const fullscreen_vert;
extern const char* const ssao_frag;
extern const char* const horizon_surface_frag;
extern const char* const horizon_pyramid_frag;
extern const char* const horizon_frag;
extern const char* const blur_frag;
extern const char* const blur_plane_frag;
} // namespace ssao::glsl::shaders
