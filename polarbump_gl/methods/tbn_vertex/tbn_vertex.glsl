// tbn-vertex: classic per-vertex tangent-space lighting (the engines before per-pixel frames).
// scene.vert takes L and H into tangent space at each vertex with the same tbn_frame as tbn, the
// rasteriser interpolates the two vectors, and the fragment only renormalises them. Its method
// error is left in on purpose and measured: the interpolated H is not the halfway vector of the
// pixel's own view direction (it lags most on long triangles and close to the eye), and the
// tangent frame is interpolated by its effect on L rather than per pixel.
#include "chunks/tbn_frame.glsl"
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

#if defined(VERTEX_STAGE)
#include "chunks/blinn_phong.glsl"
in vec4 in_tangent;
uniform vec3 u_eye;
uniform vec3 u_light_dir;
out vec3 v_light_t;  // L and H in tangent space, per vertex
out vec3 v_half_t;
void method_vertex() {
    vec3 h = halfway(u_light_dir, normalize(u_eye - in_position));
    tbn_light_at_vertex(normalize(in_normal), in_tangent, u_light_dir, h, v_light_t, v_half_t);
}

#elif defined(FRAGMENT_STAGE)
// L and H in tangent space, interpolated from the vertices, face-flipped (T, B, N all negate).
in vec3 v_light_t;
in vec3 v_half_t;
struct TangentSpace { vec3 l_t; vec3 h_t; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(f.face * v_light_t, f.face * v_half_t); }
void light_to_tangent(TangentSpace ts, vec3 l, vec3 h, out vec3 l_t, out vec3 h_t) {
    l_t = normalize(ts.l_t);  // never zero: L is a unit vector at every vertex
    h_t = renormalize_or_zero(ts.h_t);
}
#endif
