// polar-vertex: the angles of N, L and H are computed per vertex (its vertex hook, below) and interpolated; per fragment only sin/cos and eq. 5 remain.
// Interpolated angles are not the angles of the interpolated vectors, and beta jumps by 2pi
// on a triangle that straddles beta = +-pi (direction -Z): both are this variant's method
// error, left in on purpose and measured by the benchmark.
#if defined(VERTEX_STAGE)
// the angles of N, L and H per vertex
#include "chunks/polar_angles.glsl"
#include "chunks/blinn_phong.glsl"
uniform vec3 u_eye;
uniform vec3 u_light_dir;
out vec2 v_angles_n;
out vec4 v_angles_lh;
void method_vertex() {
    v_angles_n = polar_angles(normalize(in_normal));
    vec3 h = halfway(u_light_dir, normalize(u_eye - in_position));
    v_angles_lh = vec4(polar_angles(u_light_dir), polar_angles(h));
}

#elif defined(FRAGMENT_STAGE)
#include "chunks/polar_sincos.glsl"
vec3 polar_angles_to_tangent(vec2 angles_v, vec2 angles_n) {
    return polar_rotate(vec2(sin(angles_v.x), cos(angles_v.x)),
                        vec2(sin(angles_v.y - angles_n.y), cos(angles_v.y - angles_n.y)),
                        vec2(sin(angles_n.x), cos(angles_n.x)));
}
// The interpolated angles of N, and of L (xy) and H (zw): L and H themselves are not needed
// per fragment, so this method has no to_tangent(ts, v), only light_to_tangent below.
in vec2 v_angles_n;    // alpha_N, beta_N
in vec4 v_angles_lh;   // xy: alpha_L, beta_L; zw: alpha_H, beta_H
struct TangentSpace { vec2 angles_n; vec4 angles_lh; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(v_angles_n, v_angles_lh); }
void light_to_tangent(TangentSpace ts, vec3 l, vec3 h, out vec3 l_t, out vec3 h_t) {
    l_t = polar_angles_to_tangent(ts.angles_lh.xy, ts.angles_n);
    h_t = polar_angles_to_tangent(ts.angles_lh.zw, ts.angles_n);  // H per vertex: never zero there
}
#endif
