// flat: the floor for lighting. No normal map (NO_NORMAL_MAP makes N' = +Z), so only N.v
// matters and no frame is built; nothing per vertex.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
struct TangentSpace { vec3 n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(f.n); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return vec3(0.0, 0.0, dot(ts.n, v)); }
#include "chunks/light_to_tangent.glsl"
#endif
