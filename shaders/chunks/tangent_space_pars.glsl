// The fragment hook: one TangentSpace per method, built once per fragment by
// tangent_space(Fragment f) from the host's inputs (struct Fragment, below) and the method's
// own varyings (declared in its branch, written by its vertex hook in chunks/method_vertex_pars.glsl),
// then applied to L and H (to_tangent), or, under SHADE_IN_WORLD, to the map's normal
// (normal_to_world; to_tangent then only feeds the L'' output). A method whose L'' and H'' come
// from elsewhere (interpolated per vertex) defines its own light_to_tangent and
// OWN_LIGHT_TO_TANGENT. Every METHOD_* define here belongs to one record in
// polarbump_gl/methods/registry.py, and each branch includes that record's chunk
// (tests/test_method_records.py checks both).

// What every method's tangent_space() may read besides its own varyings: the face-flipped unit
// normal, the face sign (+1, or -1 on a DOUBLE_SIDED back face), the position and the uv.
struct Fragment { vec3 n; float face; vec3 position; vec2 uv; };

#if defined(METHOD_TBN)
#include "chunks/tbn_pars.glsl"
struct TangentSpace { mat3 tbn; };
in vec4 v_tangent;
TangentSpace tangent_space(Fragment f) { return TangentSpace(tbn_frame(f.n, f.face * v_tangent)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }

#elif defined(METHOD_TBN_WORLD)
#include "chunks/tbn_pars.glsl"
#include "chunks/tbn_world_pars.glsl"
struct TangentSpace { mat3 tbn; };
in vec4 v_tangent;
TangentSpace tangent_space(Fragment f) { return TangentSpace(tbn_frame(f.n, f.face * v_tangent)); }
vec3 normal_to_world(TangentSpace ts, vec3 n_map) { return tbn_to_world(ts.tbn, n_map); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }

#elif defined(METHOD_TBN_VERTEX)
#include "chunks/tbn_pars.glsl"
#include "chunks/tbn_vertex_pars.glsl"
// L and H in tangent space, interpolated from the vertices, face-flipped (T, B, N all negate).
in vec3 v_light_t;
in vec3 v_half_t;
struct TangentSpace { vec3 l_t; vec3 h_t; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(f.face * v_light_t, f.face * v_half_t); }
#define OWN_LIGHT_TO_TANGENT
void light_to_tangent(TangentSpace ts, vec3 l, vec3 h, out vec3 l_t, out vec3 h_t) {
    l_t = normalize(ts.l_t);  // never zero: L is a unit vector at every vertex
    h_t = renormalize_or_zero(ts.h_t);
}

#elif defined(METHOD_POLAR_WORLD)
#include "chunks/polar_world_pars.glsl"
in PolarTwists v_polar_twist;  // chart A, and under two charts chart A2 too
struct TangentSpace { vec3 n; PolarWorldChart chart; float w; };
TangentSpace tangent_space(Fragment f) {
    vec3 n = f.n;
    PolarTwists twists = v_polar_twist;
    float w = polar_world_handedness(twists);
#ifdef DOUBLE_SIDED
    if (!gl_FrontFacing) { twists = polar_world_back_face(twists); w = -w; }
#endif
    return TangentSpace(n, polar_world_chart(n, twists), w);
}
vec3 normal_to_world(TangentSpace ts, vec3 n_map) { return polar_world_to_world(ts.n, ts.chart, ts.w, n_map); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_world_to_tangent(ts.n, ts.chart, ts.w, v); }

#elif defined(METHOD_POLAR_WORLD_LEAN)
#include "chunks/polar_world_pars.glsl"
#include "chunks/polar_world_lean_pars.glsl"
in PolarTwists v_polar_twist;  // polar-world's vertex stage (chunks/method_vertex_pars.glsl)
struct TangentSpace { vec3 n; PolarLeanChart chart; float w; };
TangentSpace tangent_space(Fragment f) {
    vec3 n = f.n;
    PolarLeanChart chart = polar_lean_chart(n, v_polar_twist);
    float w = polar_lean_handedness(chart);
#ifdef DOUBLE_SIDED
    if (!gl_FrontFacing) { chart.twist.y = -chart.twist.y; w = -w; }  // polar_world_back_face on the chart's pair
#endif
    return TangentSpace(n, chart, w);
}
vec3 normal_to_world(TangentSpace ts, vec3 n_map) { return polar_lean_to_world(ts.n, ts.chart, ts.w, n_map); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_lean_to_tangent(ts.n, ts.chart, ts.w, v); }

#elif defined(METHOD_POLAR)
#include "chunks/polar_pars.glsl"
struct TangentSpace { vec2 angles_n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(polar_angles(f.n)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_to_tangent(v, ts.angles_n); }

#elif defined(METHOD_POLAR_STABLE)
#include "chunks/polar_stable_pars.glsl"
struct TangentSpace { vec4 sc_n; };  // sin/cos of alpha_N and beta_N
TangentSpace tangent_space(Fragment f) { return TangentSpace(polar_sincos(f.n)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_stable_to_tangent(v, ts.sc_n); }

#elif defined(METHOD_POLAR_SAFE)
#include "chunks/polar_safe_pars.glsl"
struct TangentSpace { vec4 sc_n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(polar_safe_sincos(f.n)); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_safe_to_tangent(v, ts.sc_n); }

#elif defined(METHOD_POLAR_TWIST)
#include "chunks/polar_twist_pars.glsl"
struct TangentSpace { PolarChart chart; float w; };
in vec4 v_twist;       // (cos, sin) of the twist in two charts
in float v_handedness; // and w
TangentSpace tangent_space(Fragment f) {
    vec3 n = f.n;
    vec4 twists = v_twist;
    float w = v_handedness;
#ifdef DOUBLE_SIDED
    // a back face is shaded with N, T, B negated; in the polar frame of -N, T_p flips and
    // B_p stays, so gamma -> -gamma; w -> -w keeps B = w cross(N, T)
    if (!gl_FrontFacing) { twists.yw = -twists.yw; w = -w; }
#endif
    return TangentSpace(polar_twist_chart(n, twists), w);
}
vec3 to_tangent(TangentSpace ts, vec3 v) {
    return twist_to_uv(polar_stable_to_tangent(ts.chart.rotation * v, ts.chart.sc_n), ts.chart.twist, ts.w);
}

#elif defined(METHOD_FLAT)
// No normal map (NO_NORMAL_MAP makes N' = +Z), so only N.v matters and no frame is built.
struct TangentSpace { vec3 n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(f.n); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return vec3(0.0, 0.0, dot(ts.n, v)); }

#elif defined(METHOD_FETCH)
// The map's normal used as if it were world space: L and H untransformed in x and y; z is
// N.v, so the horizon test (L''.z > 0) is the geometric one every method shares. A cost
// floor for any normal-mapping method (one dot per vector), not a correct one.
struct TangentSpace { vec3 n; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(f.n); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return vec3(v.xy, dot(ts.n, v)); }

#elif defined(METHOD_TBN_DERIV)
#include "chunks/tbn_pars.glsl"
#include "chunks/tbn_deriv_pars.glsl"
struct TangentSpace { mat3 tbn; };
TangentSpace tangent_space(Fragment f) {
    return TangentSpace(cotangent_frame(f.n, f.position, f.uv));
}
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }

#elif defined(METHOD_POLAR_LUT)
#include "chunks/polar_pars.glsl"
#include "chunks/polar_sincos_pars.glsl"
#include "chunks/polar_lut_pars.glsl"
struct TangentSpace { vec2 angles_n; vec2 sc_an; };
TangentSpace tangent_space(Fragment f) {
    vec2 a = polar_angles(f.n);
    return TangentSpace(a, table_sin_cos(a.x));
}
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_lut_to_tangent(v, ts.angles_n, ts.sc_an); }

#elif defined(METHOD_POLAR_VERTEX)
#include "chunks/polar_sincos_pars.glsl"
#include "chunks/polar_vertex_pars.glsl"
// The interpolated angles of N, and of L (xy) and H (zw): L and H themselves are not needed
// per fragment, so this method has no to_tangent(ts, v), only light_to_tangent below.
in vec2 v_angles_n;    // alpha_N, beta_N
in vec4 v_angles_lh;   // xy: alpha_L, beta_L; zw: alpha_H, beta_H
struct TangentSpace { vec2 angles_n; vec4 angles_lh; };
TangentSpace tangent_space(Fragment f) { return TangentSpace(v_angles_n, v_angles_lh); }
#define OWN_LIGHT_TO_TANGENT
void light_to_tangent(TangentSpace ts, vec3 l, vec3 h, out vec3 l_t, out vec3 h_t) {
    l_t = polar_angles_to_tangent(ts.angles_lh.xy, ts.angles_n);
    h_t = polar_angles_to_tangent(ts.angles_lh.zw, ts.angles_n);  // H per vertex: never zero there
}

#else
#error "no METHOD_* define"
#endif

// L'' and H'' for main(). H is zero when L = -V: then H'' = 0 (no specular), and no method
// is asked to rotate a zero vector (eq. 5 would turn it into a unit one).
#ifndef OWN_LIGHT_TO_TANGENT
void light_to_tangent(TangentSpace ts, vec3 l, vec3 h, out vec3 l_t, out vec3 h_t) {
    l_t = to_tangent(ts, l);
    h_t = dot(h, h) > 0.0 ? to_tangent(ts, h) : vec3(0.0);
}
#endif
