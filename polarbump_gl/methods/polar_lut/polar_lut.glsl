// polar-lut: eq. 5 with sine and cosine read from a table, as the paper proposes. The angles
// still come from asin/atan (chunks/polar_angles.glsl): the paper tabulates only sin and cos.
// u_trig_table is one row of N texels, RG = (sin, cos) of theta_i = -2pi + 4pi (i + 0.5) / N,
// so u = theta / (4pi) + 0.5 covers [-2pi, 2pi), the range of d = beta_v - beta_n; GL_REPEAT
// wraps the ends onto the next period (the table holds two whole periods). Nearest or linear
// filtering is the method's choice (its record); level 0 only, so no derivatives are needed.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
#include "chunks/polar_angles.glsl"
#include "chunks/polar_sincos.glsl"
uniform sampler2D u_trig_table;

vec2 table_sin_cos(float theta) {
    return textureLod(u_trig_table, vec2(theta * 0.07957747154594767 + 0.5, 0.5), 0.0).rg;
}

vec3 polar_lut_to_tangent(vec3 v, vec2 angles_n, vec2 sc_an) {
    vec2 angles_v = polar_angles(v);
    return polar_rotate(table_sin_cos(angles_v.x), table_sin_cos(angles_v.y - angles_n.y), sc_an);
}
struct TangentSpace { vec2 angles_n; vec2 sc_an; };
TangentSpace tangent_space(Fragment f) {
    vec2 a = polar_angles(f.n);
    return TangentSpace(a, table_sin_cos(a.x));
}
vec3 to_tangent(TangentSpace ts, vec3 v) { return polar_lut_to_tangent(v, ts.angles_n, ts.sc_an); }
#include "chunks/light_to_tangent.glsl"
#endif
