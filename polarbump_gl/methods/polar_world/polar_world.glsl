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
// The vertex stores chart A's twist as (cos g, sin g), two floats, its length carrying the
// handedness: 1 for w = +1, MIRROR_SCALE for w = -1. POLAR_ONE_CHART (a mesh whose vertex normals
// all stay 45 degrees from +-A): chart A only, and scene.vert passes the pair through. Otherwise
// two charts, A and A2 perpendicular to it, as polar-twist: a fragment uses the chart whose axis
// is farther from N, and scene.vert derives chart A2's twist (polar_world_vertex).
// Interpolation shortens a 2-vector only by the spread of its corners' angles: at most
// cos(60 deg) * 3 = 1.5 for corners up to 120 degrees apart, so |t|^2 > 2.25 decodes w exactly
// except where a UV frame turns by more than that within a triangle (a UV singularity, where no
// tangent frame is meaningful).
const float MIRROR_SCALE = 3.0;

uniform vec3 u_polar_axis;
#ifdef POLAR_ONE_CHART
#define PolarTwists vec2  // (cos, sin) on chart A: the varying carries nothing else
#else
#define PolarTwists vec4  // xy on chart A, zw on chart A2
uniform vec3 u_polar_axis2;
#endif

// scene.vert, two charts: chart A2's twist is chart A's turned by the angle d between the two
// polar frames at N. With A3 = cross(A, A2) and (p, q, r) = (A.N, A2.N, A3.N):
// T_p . T_p2 = -p q / k,  N . cross(T_p2, T_p) = -r / k,  k = sqrt(p^2 q^2 + r^2)
// (docs/method.md). u_polar_frame holds A, A2, A3 as columns, so N * u_polar_frame = (p, q, r).
// The rotation is linear, so chart A2's pair keeps chart A's length: only chart A's is decoded.
#ifndef POLAR_ONE_CHART
uniform mat3 u_polar_frame;

vec4 polar_world_vertex(vec2 t, vec3 n) {
    vec3 pqr = n * u_polar_frame;
    float k2 = pqr.x * pqr.x * pqr.y * pqr.y + pqr.z * pqr.z;
    vec2 d = k2 > 1e-24 ? vec2(-pqr.x * pqr.y, -pqr.z) * inversesqrt(k2) : vec2(1.0, 0.0);
    return vec4(t, t.x * d.x - t.y * d.y, t.x * d.y + t.y * d.x);
}
#endif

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
