// polar-stable: eq. 5 with sin/cos read off N (chunks/polar_stable.glsl); nothing per vertex.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
#include "chunks/polar_stable.glsl"
struct TangentSpace { vec4 sc_n; };  // sin/cos of alpha_N and beta_N
TangentSpace tangent_space(Fragment f) { return TangentSpace(polar_sincos(f.n)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_stable_to_tangent(v, ts.sc_n); }
#include "chunks/light_to_tangent.glsl"
#endif
