// polar-world: the polar frame turned onto the UV frame (as polar-twist), used the other way
// round: the map's normal is taken OUT to world space, one vector, instead of L and H in, two;
// Blinn-Phong then runs in world space with tbn-world's horizon gate dot(N, L) > 0.
// The polar frame about a unit axis A, written in world space (docs/method.md): the rows of
// eq. 5's rotation are T_p = cross(A, N) / |cross(A, N)| and B_p = cross(N, T_p), so no chart
// matrix, no asin/atan2 and no angle difference is needed. The twist g onto the UV frame, with w:
//   T = cos(g) T_p + sin(g) B_p,   B = w (cos(g) B_p - sin(g) T_p)
//   n_world = (x c - w y s) T_p + (x s + w y c) B_p + z N        (n_map = (x, y, z))
// With C = cross(A, N), D = cross(N, C) = A - (A.N) N (|D| = |C|, |C|^2 = 1 - (A.N)^2) and the
// interpolated, unnormalised t = (c, s), one inversesqrt normalises frame and twist at once:
//   n_world = ((x t.x - w y t.y) C + (x t.y + w y t.x) D) / (|C| |t|) + z N.
#if defined(VERTEX_STAGE)
#include "chunks/polar_twists.glsl"
// (cos, sin) of the twist on chart A, its length carrying the handedness w
in vec2 in_packed_twist;
out PolarTwists v_polar_twist;  // chart A, and under two charts chart A2 too
void method_vertex() {
#ifdef POLAR_ONE_CHART
    v_polar_twist = in_packed_twist;
#else
    v_polar_twist = polar_world_vertex(in_packed_twist, normalize(in_normal));
#endif
}

#elif defined(FRAGMENT_STAGE)
#include "chunks/polar_twists.glsl"
// DOUBLE_SIDED back faces: in the polar frame of -N, T_p flips and B_p stays, so g -> -g
// (as polar-twist); w -> -w keeps B = w cross(N, T).
PolarTwists polar_world_back_face(PolarTwists twists) {
#ifdef POLAR_ONE_CHART
    return vec2(twists.x, -twists.y);
#else
    return vec4(twists.x, -twists.y, twists.z, -twists.w);
#endif
}

struct PolarWorldChart { vec3 axis; float axis_n; vec2 twist; };  // A, A.N, t

PolarWorldChart polar_world_chart(vec3 n, PolarTwists twists) {
    float p = dot(n, u_polar_axis);
#ifdef POLAR_ONE_CHART
    return PolarWorldChart(u_polar_axis, p, twists);
#else
    float q = dot(n, u_polar_axis2);
    bool second = abs(p) > abs(q);
    return PolarWorldChart(second ? u_polar_axis2 : u_polar_axis, second ? q : p, second ? twists.zw : twists.xy);
#endif
}

float polar_world_handedness(PolarTwists twists) {
    return dot(twists.xy, twists.xy) > 2.25 ? -1.0 : 1.0;  // MIRROR_SCALE^2 / 4
}

// The map's normal out to world space. Where the frame is undefined (N = +-A, or corner twists
// that cancel) the geometric normal is used.
vec3 polar_world_to_world(vec3 n, PolarWorldChart ch, float w, vec3 n_map) {
    vec3 c = cross(ch.axis, n);
    vec3 d = ch.axis - ch.axis_n * n;
    float len2 = (1.0 - ch.axis_n * ch.axis_n) * dot(ch.twist, ch.twist);
    float wy = w * n_map.y;
    float a = n_map.x * ch.twist.x - wy * ch.twist.y;
    float b = n_map.x * ch.twist.y + wy * ch.twist.x;
    return len2 > 1e-12 ? (a * c + b * d) * inversesqrt(len2) + n_map.z * n : n;
}

// L'' for the angular-error output only (WRITE_TANGENT_LIGHT): the inverse of the above.
vec3 polar_world_to_tangent(vec3 n, PolarWorldChart ch, float w, vec3 v) {
    vec3 c = cross(ch.axis, n);
    vec3 d = ch.axis - ch.axis_n * n;
    float len2 = (1.0 - ch.axis_n * ch.axis_n) * dot(ch.twist, ch.twist);
    vec2 p = vec2(dot(c, v), dot(d, v)) * (len2 > 1e-12 ? inversesqrt(len2) : 0.0);
    vec2 t = ch.twist;
    return vec3(t.x * p.x + t.y * p.y, w * (t.x * p.y - t.y * p.x), dot(n, v));
}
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
#endif
