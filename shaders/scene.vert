#version 330 core
// vertex(): world-space varyings for scene.frag. Meshes arrive in world space, so there
// is no model matrix. HAS_TANGENT: the method needs the per-vertex tangent (xyz, w).

in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;
#ifdef HAS_TANGENT
in vec4 in_tangent;
out vec4 v_tangent;
#endif

uniform mat4 u_view_proj;

out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;

void main() {
    v_position = in_position;
    v_normal = in_normal;
    v_uv = in_uv;
#ifdef HAS_TANGENT
    v_tangent = in_tangent;
#endif
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
