// The vertex hook: each method's attributes beyond position, normal and uv, the varyings it
// hands to its fragment hook (chunks/tangent_space_pars.glsl), and method_vertex(), which
// scene.vert calls after writing v_position, v_normal and v_uv. A method that needs none of
// these has no branch here and gets the empty hook at the end. Each `in` is one of its record's
// attributes (methods/attributes.py; tests/test_method_records.py checks both).

#if defined(METHOD_TBN) || defined(METHOD_TBN_WORLD)
in vec4 in_tangent;
out vec4 v_tangent;
void method_vertex() { v_tangent = in_tangent; }

#elif defined(METHOD_TBN_VERTEX)
#include "chunks/tbn_pars.glsl"
#include "chunks/blinn_phong_pars.glsl"
#include "chunks/tbn_vertex_pars.glsl"
in vec4 in_tangent;
uniform vec3 u_eye;
uniform vec3 u_light_dir;
out vec3 v_light_t;  // L and H in tangent space, per vertex
out vec3 v_half_t;
void method_vertex() {
    vec3 h = halfway(u_light_dir, normalize(u_eye - in_position));
    tbn_light_at_vertex(normalize(in_normal), in_tangent, u_light_dir, h, v_light_t, v_half_t);
}

#elif defined(METHOD_POLAR_TWIST)
// polar-twist (polar_frame.py): (cos, sin) of the twist in two charts, and w
in vec4 in_twist;
in float in_handedness;
out vec4 v_twist;
out float v_handedness;
void method_vertex() {
    v_twist = in_twist;
    v_handedness = in_handedness;
}

#elif defined(METHOD_POLAR_WORLD) || defined(METHOD_POLAR_WORLD_LEAN)
// polar-world and polar-world-lean share one vertex stage
#include "chunks/polar_world_pars.glsl"
// (cos, sin) of the twist on chart A, its length carrying the handedness w
in vec2 in_packed_twist;
out PolarTwists v_polar_twist;  // chart A, and under two charts chart A2 too
void method_vertex() {
#ifdef POLAR_ONE_CHART
    v_polar_twist = in_packed_twist;
#else
    v_polar_twist = polar_world_vertex(in_packed_twist, normalize(in_normal));
#endif
}

#elif defined(METHOD_POLAR_VERTEX)
// the angles of N, L and H per vertex (chunks/polar_vertex_pars.glsl)
#include "chunks/polar_pars.glsl"
#include "chunks/blinn_phong_pars.glsl"
uniform vec3 u_eye;
uniform vec3 u_light_dir;
out vec2 v_angles_n;
out vec4 v_angles_lh;
void method_vertex() {
    v_angles_n = polar_angles(normalize(in_normal));
    vec3 h = halfway(u_light_dir, normalize(u_eye - in_position));
    v_angles_lh = vec4(polar_angles(u_light_dir), polar_angles(h));
}

#else
void method_vertex() {}
#endif
