// tbn-world: the map's normal taken out to world space with ONE mat3 product, and Blinn-Phong in
// world space. This is what three.js (normal_fragment_maps with USE_TANGENT), Filament and the
// glTF sample viewer do; tbn (eq. 1) instead takes two vectors, L and H, into tangent space.
//   n_world = normalize(mat3(T, B, N) n_map)
// The horizon gate: tbn's L''.z > 0 is dot(L, N) * inversesqrt(|transpose(TBN) L|^2) > 0, and the
// factor is positive, so it is exactly dot(N, L) > 0 with the same N (the interpolated normal,
// normalised and face-flipped) that tbn_frame puts in the third column (docs/method.md).
// Needs tbn_pars.glsl.

vec3 tbn_to_world(mat3 tbn, vec3 n_map) {
    return normalize(tbn * n_map);
}
