// polar-world-lean: polar-world (chunks/polar_twists.glsl: the same vertex data, vertex stage,
// charts and handedness) with the fragment maths rearranged for fewer GPU instructions, found
// against ACO's statistics (`render.py isa`, docs/benchmark.md's GPU-code section):
// - the frame normalisation folded into the two map coefficients, and D = A - (A.N) N folded
//   into A and N:  n_world = a' C + b' A + (z - b' A.N) N,  a' = a / (|C| |t|), b' = b / (|C| |t|)
//   (three vector operations fewer than ((a C + b D) / (|C| |t|) + z N));
// - w decoded from the chosen chart's pair, whose |t|^2 the normalisation needs anyway, instead
//   of chart A's: both pairs carry w in their length (a rotation keeps it), and the chosen chart's
//   pair is the one whose corners' angles spread least (chart A's twist turns fast near +-A,
//   where chart A2 is chosen), so the decode's margin (|t|^2 > 2.25) is at least as wide there;
// - the degenerate frame's test returns before the frame is built, as a branch (ACO weighs code
//   under a divergent branch at 0.75; polar-world and tbn-world have such branches too).
// Not done: |t|^2 of chart A for both charts. Chart A2's pair has chart A's length at a vertex
// (a rotation), but the rotation differs per vertex, so the interpolated pairs' lengths differ
// (method error p99.9 8.8 levels on the default scene when tried).
// - chart A2 chosen by A + s (A2 - A), s = 0 or 1, with A2 - A a uniform: one multiply-add per
//   component instead of a move and a select. s = 1 gives A2 to within a float32 rounding of A2 - A.
#if defined(VERTEX_STAGE)
#include "chunks/polar_twists.glsl"
// (cos, sin) of the twist on chart A, its length carrying the handedness w (as polar-world)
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
#ifndef POLAR_ONE_CHART
uniform vec3 u_polar_axis_delta;  // A2 - A
#endif

struct PolarLeanChart { vec3 axis; float axis_n; vec2 twist; };  // A, A.N, t

PolarLeanChart polar_lean_chart(vec3 n, PolarTwists twists) {
    float p = dot(n, u_polar_axis);
#ifdef POLAR_ONE_CHART
    return PolarLeanChart(u_polar_axis, p, twists);
#else
    float q = dot(n, u_polar_axis2);
    bool second = abs(p) > abs(q);
    vec3 axis = u_polar_axis + (second ? 1.0 : 0.0) * u_polar_axis_delta;
    return PolarLeanChart(axis, second ? q : p, second ? twists.zw : twists.xy);
#endif
}

float polar_lean_handedness(PolarLeanChart ch) {
    return dot(ch.twist, ch.twist) > 2.25 ? -1.0 : 1.0;  // MIRROR_SCALE^2 / 4, as polar_world_handedness
}

// The map's normal out to world space; where the frame is undefined (N = +-A, or corner twists
// that cancel) the geometric normal, as polar-world.
vec3 polar_lean_to_world(vec3 n, PolarLeanChart ch, float w, vec3 n_map) {
    float len2 = (1.0 - ch.axis_n * ch.axis_n) * dot(ch.twist, ch.twist);
    if (!(len2 > 1e-12)) return n;
    float r = inversesqrt(len2);
    float wy = w * n_map.y;
    float a = (n_map.x * ch.twist.x - wy * ch.twist.y) * r;
    float b = (n_map.x * ch.twist.y + wy * ch.twist.x) * r;
    return a * cross(ch.axis, n) + b * ch.axis + (n_map.z - b * ch.axis_n) * n;
}

// L'' for the angular-error output only (WRITE_TANGENT_LIGHT): the inverse of the above.
vec3 polar_lean_to_tangent(vec3 n, PolarLeanChart ch, float w, vec3 v) {
    float len2 = (1.0 - ch.axis_n * ch.axis_n) * dot(ch.twist, ch.twist);
    float r = len2 > 1e-12 ? inversesqrt(len2) : 0.0;
    vec2 p = vec2(dot(cross(ch.axis, n), v), dot(ch.axis, v) - ch.axis_n * dot(n, v)) * r;
    vec2 t = ch.twist;
    return vec3(t.x * p.x + t.y * p.y, w * (t.x * p.y - t.y * p.x), dot(n, v));
}
in PolarTwists v_polar_twist;
struct TangentSpace { vec3 n; PolarLeanChart chart; float w; };
TangentSpace tangent_space(Fragment f) {
    vec3 n = f.n;
    PolarLeanChart chart = polar_lean_chart(n, v_polar_twist);
    float w = polar_lean_handedness(chart);
#ifdef DOUBLE_SIDED
    if (!gl_FrontFacing) { chart.twist.y = -chart.twist.y; w = -w; }  // the back face's flip on the chart's pair
#endif
    return TangentSpace(n, chart, w);
}
vec3 normal_to_world(TangentSpace ts, vec3 n_map) { return polar_lean_to_world(ts.n, ts.chart, ts.w, n_map); }
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_lean_to_tangent(ts.n, ts.chart, ts.w, v); }
#endif
