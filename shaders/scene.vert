#version 330 core
// vertex(): world-space varyings for scene.frag. Meshes arrive in world space, so there
// is no model matrix. HAS_TANGENT: the method needs the per-vertex tangent (xyz, w).

in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;
#ifdef HAS_TANGENT
in vec4 in_tangent;
#ifndef METHOD_TBN_VERTEX
out vec4 v_tangent;
#endif
#endif
#ifdef HAS_TWIST
// polar-twist (polar_frame.py): (cos, sin) of the twist in two charts, and w
in vec4 in_twist;
out vec4 v_twist;
#endif
#ifdef HAS_HANDEDNESS
in float in_handedness;
out float v_handedness;
#endif

#ifdef HAS_PACKED_TWIST
// polar-world (chunks/polar_world_pars.glsl): (cos, sin) of the twist on chart A, its length
// carrying the handedness w
in vec2 in_packed_twist;
#ifdef POLAR_ONE_CHART
out vec2 v_polar_twist;  // (cos, sin) of the twist on chart A
#else
out vec4 v_polar_twist;  // and on chart A2
#endif
#endif

uniform mat4 u_view_proj;
// the reference's visibility pass must cover exactly these pixels: GLSL guarantees equal
// positions across two different shaders only for an invariant output
invariant gl_Position;

#ifdef METHOD_POLAR_VERTEX
// polar-vertex (chunks/polar_vertex_pars.glsl): the angles of N, L and H per vertex.
#include "chunks/polar_pars.glsl"
#include "chunks/blinn_phong_pars.glsl"
uniform vec3 u_eye;
uniform vec3 u_light_dir;
out vec2 v_angles_n;
out vec4 v_angles_lh;
#endif

#if defined(METHOD_TBN_VERTEX) || defined(METHOD_POLAR_WORLD) || defined(METHOD_POLAR_WORLD_LEAN)
#include "chunks/method_vertex_pars.glsl"
#endif

out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
#ifdef BASE_UV
// the base colour's own coordinates (Mesh.base_uvs: another glTF TEXCOORD set or transform)
in vec2 in_uv_base;
out vec2 v_uv_base;
#endif

void main() {
    v_position = in_position;
    v_normal = in_normal;
    v_uv = in_uv;
#ifdef BASE_UV
    v_uv_base = in_uv_base;
#endif
#if defined(HAS_TANGENT) && !defined(METHOD_TBN_VERTEX)
    v_tangent = in_tangent;
#endif
#ifdef HAS_TWIST
    v_twist = in_twist;
#endif
#ifdef HAS_HANDEDNESS
    v_handedness = in_handedness;
#endif
#ifdef METHOD_POLAR_VERTEX
    v_angles_n = polar_angles(normalize(in_normal));
    vec3 h = halfway(u_light_dir, normalize(u_eye - in_position));
    v_angles_lh = vec4(polar_angles(u_light_dir), polar_angles(h));
#endif
#if defined(METHOD_TBN_VERTEX) || defined(METHOD_POLAR_WORLD) || defined(METHOD_POLAR_WORLD_LEAN)
    method_vertex();
#endif
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}
