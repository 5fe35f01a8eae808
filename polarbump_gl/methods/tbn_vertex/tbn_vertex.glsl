// tbn-vertex: classic per-vertex tangent-space lighting (the engines before per-pixel frames).
// scene.vert takes L and H into tangent space at each vertex with the same tbn_frame as tbn, the
// rasteriser interpolates the two vectors, and the fragment only renormalises them. Its method
// error is left in on purpose and measured: the interpolated H is not the halfway vector of the
// pixel's own view direction (it lags most on long triangles and close to the eye), and the
// tangent frame is interpolated by its effect on L rather than per pixel. Needs tbn_pars.glsl.

void tbn_light_at_vertex(vec3 n, vec4 tangent, vec3 l, vec3 h, out vec3 l_t, out vec3 h_t) {
    mat3 tbn = tbn_frame(n, tangent);
    l_t = l * tbn;  // v * M == transpose(M) * v
    h_t = h * tbn;
}

// An interpolated vector renormalised; zero stays zero (H = 0 where L = -V at a vertex).
vec3 renormalize_or_zero(vec3 v) {
    float len2 = dot(v, v);
    return len2 > 1e-12 ? v * inversesqrt(len2) : vec3(0.0);
}
