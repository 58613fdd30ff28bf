#version 430 core
// G-buffer pass, vertex stage: ssao::rasterize's vertex stage (raster/src/setup.cpp).
// Inputs: world-space positions and unit normals; u_view = ssao::view_matrix, u_projection =
// ssao::projection_matrix (column-major, as glm stores them).
// Every product is spelled out in glm's order of operations and marked precise, so a compiler may
// neither fuse a*b+c into an FMA nor reassociate: on llvmpipe the clip coordinates then have the
// same bits as the CPU's.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_view;
uniform mat4 u_projection;

out vec3 v_normal; // eye space, interpolated perspective-correct (smooth)
out vec3 v_eye;    // eye-space position: the geometry stage of gbuffer_flat.geom needs it

// glm's mat4 * vec4: (m0 x + m1 y) + (m2 z + m3 w), pairwise (glm/detail/type_mat4x4.inl).
vec4 mul_glm(mat4 m, vec4 v) {
    precise vec4 a0 = m[0] * v.x + m[1] * v.y;
    precise vec4 a1 = m[2] * v.z + m[3] * v.w;
    precise vec4 r = a0 + a1;
    return r;
}

// glm's mat3 * vec3: (m0 x + m1 y) + m2 z, left to right.
vec3 mul_glm(mat3 m, vec3 v) {
    precise vec3 r = m[0] * v.x + m[1] * v.y + m[2] * v.z;
    return r;
}

void main() {
    precise vec4 eye = mul_glm(u_view, vec4(a_position, 1.0));
    precise vec4 clip = mul_glm(u_projection, eye);
    gl_Position = clip;
    v_eye = eye.xyz;
    // The view matrix is a rotation plus a translation, so its upper 3x3 is the normal matrix.
    v_normal = mul_glm(mat3(u_view), a_normal);
}
