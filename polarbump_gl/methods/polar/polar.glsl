// polar: the paper's eq. 5 with native trig (chunks/polar_angles.glsl); nothing per vertex.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
#include "chunks/polar_angles.glsl"
struct TangentSpace { vec2 angles_n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(polar_angles(f.n)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_to_tangent(v, ts.angles_n); }
#include "chunks/light_to_tangent.glsl"
#endif
