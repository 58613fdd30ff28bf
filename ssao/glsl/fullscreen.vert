#version 430 core
// One triangle that covers the viewport, from gl_VertexID alone (draw 3 vertices, no attributes,
// an empty vertex array object bound): the SSAO and blur passes run one fragment per pixel.

void main() {
    const vec2 corner[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));
    gl_Position = vec4(corner[gl_VertexID], 0.0, 1.0);
}
