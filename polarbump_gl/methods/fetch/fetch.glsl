// fetch: the map's normal used as if it were world space: L and H untransformed in x and y; z is
// N.v, so the horizon test (L''.z > 0) is the geometric one every method shares. A cost
// floor for any normal-mapping method (one dot per vector), not a correct one.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
struct TangentSpace { vec3 n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(f.n); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return vec3(v.xy, dot(ts.n, v)); }
#include "chunks/light_to_tangent.glsl"
#endif
