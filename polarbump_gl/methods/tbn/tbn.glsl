// tbn: the classic TBN matrix, the paper's eq. 1 (chunks/tbn_frame.glsl), from the mesh's
// per-vertex tangents, which the vertex hook passes through.
#if defined(VERTEX_STAGE)
in vec4 in_tangent;
out vec4 v_tangent;
void method_vertex() { v_tangent = in_tangent; }

#elif defined(FRAGMENT_STAGE)
#include "chunks/tbn_frame.glsl"
struct TangentSpace { mat3 tbn; };
in vec4 v_tangent;
TangentSpace tangent_space(Fragment f) { return TangentSpace(tbn_frame(f.n, f.face * v_tangent)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }
#include "chunks/light_to_tangent.glsl"
#endif
