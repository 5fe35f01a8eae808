// blinn-phong: the paper's lighting model (chunks/blinn_phong.glsl), summed over the lights:
//   I = I_a C + sum_i I_i (k_d C max(0, N'.L_i'') + k_s max(0, N'.H_i'')^n)
// I_i is light i's radiance (colour times intensity times its falloff, chunks/lights.glsl); the
// paper's one light is the directional light of colour 1. V is not read.
#include "chunks/blinn_phong.glsl"
uniform float u_kd;
uniform float u_ks;
uniform float u_shininess;
struct ShadingInputs { Surface s; };
ShadingInputs shading_inputs(vec3 base, vec2 uv, vec2 base_uv) {
    return ShadingInputs(Surface(base, u_kd, u_ks, u_shininess));
}
vec3 ambient_term(ShadingInputs m, float ambient) { return ambient * m.s.base; }
vec3 direct_term(vec3 n, vec3 l, vec3 h, vec3 v, ShadingInputs m, vec3 radiance) {
    float diffuse = max(dot(n, l), 0.0);
    float specular = pow(max(dot(n, h), 0.0), m.s.shininess);
    return radiance * (m.s.kd * m.s.base * diffuse + m.s.ks * specular);
}
vec3 finish_shading(ShadingInputs m, vec3 c) { return c; }
