#version 330 core
// Visibility buffer for the NumPy reference: the mesh drawn unindexed, three vertices per
// triangle, so gl_VertexID % 3 names the corner. gl_Position is computed exactly as in
// scene.vert, so both passes cover the same pixels.

in vec3 in_position;
uniform mat4 u_view_proj;
invariant gl_Position;  // as in scene.vert, so both passes rasterise identically
out vec3 v_bary;
#ifdef ALPHA_MASK
in vec2 in_uv;  // the corner's base-colour uv, for the alpha test (chunks/alpha_mask.glsl)
out vec2 v_uv;
#endif

void main() {
    int corner = gl_VertexID % 3;
    v_bary = vec3(corner == 0, corner == 1, corner == 2);
#ifdef ALPHA_MASK
    v_uv = in_uv;
#endif
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
