// Dispatch: one TangentSpace per method, built once per fragment, then applied to L and H.

#if defined(METHOD_TBN)
#include "chunks/tbn_pars.glsl"
struct TangentSpace { mat3 tbn; };
TangentSpace tangent_space(vec3 n, vec4 tangent) { return TangentSpace(tbn_frame(n, tangent)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }

#elif defined(METHOD_POLAR)
#include "chunks/polar_pars.glsl"
struct TangentSpace { vec2 angles_n; };
TangentSpace tangent_space(vec3 n) { return TangentSpace(polar_angles(n)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_to_tangent(v, ts.angles_n); }

// -- hard-case variants (issue 4) go here --
// -- benchmark variants (issue 5) go here --

#else
#error "no METHOD_* define"
#endif
