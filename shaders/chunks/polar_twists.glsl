// The twist pairs polar-world and polar-world-lean store per vertex, and their vertex stage
// (methods/polar_world/polar_world.glsl has the frame they turn; docs/method.md).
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
