#version 430 core
// G-buffer pass, fragment stage. Attachments: depth in GL_DEPTH_COMPONENT32F (fixed-function,
// test LESS, cleared to 1.0, glDepthRange(0, 1)); location 0: eye-space unit normal in
// RGBA32F (cleared to 0); location 1: the index of the input triangle in R32UI (cleared to
// 0xffffffff, ssao::kNoPrimitive). The mesh must be drawn as one GL_TRIANGLES call so that
// gl_PrimitiveID is the triangle's index in Mesh::indices / 3.
// Define SSAO_FLAT_NORMALS when gbuffer_flat.geom is linked in (meshes without normals).

#ifdef SSAO_FLAT_NORMALS
flat in vec3 v_face_normal;
#else
in vec3 v_normal;
#endif

layout(location = 0) out vec4 o_normal;
layout(location = 1) out uint o_prim_id;

void main() {
#ifdef SSAO_FLAT_NORMALS
    precise vec3 n = v_face_normal;
#else
    precise vec3 n = v_normal;
#endif
    // Interpolation leaves the normal shorter than 1: n * (1 / |n|) as the rasterizer's resolve.
    precise float len2 = n.x * n.x + n.y * n.y + n.z * n.z;
    // Opposite vertex normals cancelling: the rasterizer then takes the vertex with the largest
    // barycentric weight, which a fragment shader cannot see; +z is the closest portable stand-in.
    if (!(len2 > 0.0) || isinf(len2))
        n = vec3(0.0, 0.0, 1.0);
    else
        n = n * (1.0 / sqrt(len2));
    o_normal = vec4(n, 0.0);
    o_prim_id = uint(gl_PrimitiveID);
}
