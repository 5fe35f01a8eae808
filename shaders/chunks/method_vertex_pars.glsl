// The per-vertex part of the methods that have one beyond passing attributes through
// (polar-vertex keeps its own block in scene.vert). Included by scene.vert after its inputs
// and outputs are declared; method_vertex() writes this method's extra varyings.

#if defined(METHOD_TBN_VERTEX)
#include "chunks/tbn_pars.glsl"
#include "chunks/blinn_phong_pars.glsl"
#include "chunks/tbn_vertex_pars.glsl"
uniform vec3 u_eye;
uniform vec3 u_light_dir;
out vec3 v_light_t;
out vec3 v_half_t;
void method_vertex() {
    vec3 h = halfway(u_light_dir, normalize(u_eye - in_position));
    tbn_light_at_vertex(normalize(in_normal), in_tangent, u_light_dir, h, v_light_t, v_half_t);
}

#elif defined(METHOD_POLAR_WORLD) || defined(METHOD_POLAR_WORLD_LEAN)  // the same vertex stage
#include "chunks/polar_world_pars.glsl"
void method_vertex() {
#ifdef POLAR_ONE_CHART
    v_polar_twist = in_packed_twist;
#else
    v_polar_twist = polar_world_vertex(in_packed_twist, normalize(in_normal));
#endif
}
#endif
