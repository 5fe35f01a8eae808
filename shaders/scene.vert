#version 330 core
// vertex(): world-space varyings for scene.frag. Meshes arrive in world space, so there
// is no model matrix. The method's own attributes, varyings and per-vertex work are its
// vertex hook, method_vertex(), in its own GLSL (its include "method": gl/shaders.py).

in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;

uniform mat4 u_view_proj;
// the reference's visibility pass must cover exactly these pixels: GLSL guarantees equal
// positions across two different shaders only for an invariant output
invariant gl_Position;

out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
#ifdef BASE_UV
// the base colour's own coordinates (Mesh.base_uvs: another glTF TEXCOORD set or transform)
in vec2 in_uv_base;
out vec2 v_uv_base;
#endif

#define VERTEX_STAGE
#include "method"

void main() {
    v_position = in_position;
    v_normal = in_normal;
    v_uv = in_uv;
#ifdef BASE_UV
    v_uv_base = in_uv_base;
#endif
    method_vertex();
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
