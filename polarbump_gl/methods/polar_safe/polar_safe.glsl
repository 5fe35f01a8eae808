// polar-safe: polar-stable about a per-mesh axis away from every vertex normal
// (chunks/polar_rotation.glsl: u_polar_rotation); nothing per vertex.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
#include "chunks/polar_rotation.glsl"
struct TangentSpace { vec4 sc_n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(polar_safe_sincos(f.n)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_safe_to_tangent(v, ts.sc_n); }
#include "chunks/light_to_tangent.glsl"
#endif
