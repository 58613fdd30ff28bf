#version 430 core
// G-buffer pass, geometry stage, only for meshes without normals: the face normal that
// ssao::rasterize computes from eye-space positions (cross of the two edges from vertex 0,
// normalized; counter-clockwise is the front). Triangles whose normal cannot be normalized are
// dropped, as the rasterizer drops them. gl_PrimitiveID is passed through so the fragment stage
// still sees the index of the input triangle.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in vec3 v_eye[];
flat out vec3 v_face_normal;

void main() {
    precise vec3 e1 = v_eye[1] - v_eye[0];
    precise vec3 e2 = v_eye[2] - v_eye[0];
    // glm::cross and glm::dot, in their order of operations.
    precise vec3 c = vec3(e1.y * e2.z - e2.y * e1.z, e1.z * e2.x - e2.z * e1.x,
                          e1.x * e2.y - e2.x * e1.y);
    precise float len2 = c.x * c.x + c.y * c.y + c.z * c.z;
    if (!(len2 > 0.0) || isinf(len2)) return;
    precise vec3 n = c * (1.0 / sqrt(len2));
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        v_face_normal = n;
        EmitVertex();
    }
    EndPrimitive();
}
