// tbn-world: the map's normal taken out to world space with ONE mat3 product, and Blinn-Phong in
// world space. This is what three.js (normal_fragment_maps with USE_TANGENT), Filament and the
// glTF sample viewer do; tbn (eq. 1) instead takes two vectors, L and H, into tangent space.
//   n_world = normalize(mat3(T, B, N) n_map)
// The horizon gate: tbn's L''.z > 0 is dot(L, N) * inversesqrt(|transpose(TBN) L|^2) > 0, and the
// factor is positive, so it is exactly dot(N, L) > 0 with the same N (the interpolated normal,
// normalised and face-flipped) that tbn_frame puts in the third column (docs/method.md).
#if defined(VERTEX_STAGE)
in vec4 in_tangent;
out vec4 v_tangent;
void method_vertex() { v_tangent = in_tangent; }

#elif defined(FRAGMENT_STAGE)
#include "chunks/tbn_frame.glsl"
vec3 tbn_to_world(mat3 tbn, vec3 n_map) {
    return normalize(tbn * n_map);
}
struct TangentSpace { mat3 tbn; };
in vec4 v_tangent;
TangentSpace tangent_space(Fragment f) { return TangentSpace(tbn_frame(f.n, f.face * v_tangent)); }
vec3 normal_to_world(TangentSpace ts, vec3 n_map) { return tbn_to_world(ts.tbn, n_map); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }
#endif
