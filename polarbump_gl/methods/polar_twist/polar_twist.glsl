// polar-twist: the polar frame turned about N by a per-vertex angle gamma onto the UV tangent
// frame, so a normal map authored in UV tangent space (MikkTSpace, glTF, bakers) is read in its
// own frame. With w = -1 on mirrored UV islands:
//   T = cos(g) T_p + sin(g) B_p,  B = w cross(N, T) = w (cos(g) B_p - sin(g) T_p)
// so from the polar coordinates p = (T_p.v, B_p.v, N.v):
//   v''.x = cos(g) p.x + sin(g) p.y,  v''.y = w (cos(g) p.y - sin(g) p.x),  v''.z = p.z.
// Two charts (polar_frame.py): polar about A (u_polar_rotation) and about A2 perpendicular to
// it (u_polar_rotation2); each vertex carries (cos, sin) of its twist in both. A fragment uses
// the chart whose axis is farther from N (at least 45 degrees), so it never evaluates a polar
// frame near its singularity, where the frame turns too fast within a triangle for the
// interpolated twist to follow it. The rasteriser interpolates (cos, sin) as a 2-vector,
// renormalised here: no +-pi wrap. Corners a half turn apart would cancel (only at a UV
// singularity, e.g. a UV sphere's pole): then gamma = 0.
#if defined(VERTEX_STAGE)
// (cos, sin) of the twist in two charts, and w (geometry/polar_frame.py)
in vec4 in_twist;
in float in_handedness;
out vec4 v_twist;
out float v_handedness;
void method_vertex() {
    v_twist = in_twist;
    v_handedness = in_handedness;
}

#elif defined(FRAGMENT_STAGE)
#include "chunks/polar_rotation.glsl"

uniform mat3 u_polar_rotation2;

struct PolarChart { mat3 rotation; vec4 sc_n; vec2 twist; };

PolarChart polar_twist_chart(vec3 n, vec4 twists) {
    vec3 n1 = u_polar_rotation * n;
    vec3 n2 = u_polar_rotation2 * n;
    bool second = abs(n1.y) > abs(n2.y);  // n1.y = N.A, n2.y = N.A2
    return PolarChart(second ? u_polar_rotation2 : u_polar_rotation, polar_sincos(second ? n2 : n1),
                      second ? twists.zw : twists.xy);
}

vec3 twist_to_uv(vec3 p, vec2 twist, float w) {
    float len2 = dot(twist, twist);
    vec2 cs = len2 > 1e-12 ? twist * inversesqrt(len2) : vec2(1.0, 0.0);
    return vec3(cs.x * p.x + cs.y * p.y, w * (cs.x * p.y - cs.y * p.x), p.z);
}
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
#include "chunks/light_to_tangent.glsl"
#endif
