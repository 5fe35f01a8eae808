// pbr: the glTF 2.0 metallic-roughness BRDF, as the specification's Appendix B ("BRDF
// Implementation") writes it; N, L, H, V unit, in one frame:
//   c_diff = mix(baseColor, 0, metallic)      f0 = mix(0.04, baseColor, metallic)
//   alpha = roughness^2
//   F   = f0 + (1 - f0) (1 - |V.H|)^5                                       (Schlick)
//   D   = alpha^2 chi+(N.H) / (pi ((N.H)^2 (alpha^2 - 1) + 1)^2)           (Trowbridge-Reitz, GGX)
//   Vis = chi+(H.L) / (|N.L| + sqrt(alpha^2 + (1 - alpha^2) (N.L)^2))
//       * chi+(H.V) / (|N.V| + sqrt(alpha^2 + (1 - alpha^2) (N.V)^2))      (height-correlated
//         Smith, Heitz 2014, with the BRDF's 1 / (4 |N.L| |N.V|) folded in)
//   f   = (1 - F) c_diff / pi + F D Vis                                     (Appendix B's fresnel_mix)
//   L_o = sum_i f radiance_i max(N.L_i, 0)  +  ambient * ao * baseColor  +  emissive
// N.L and N.V are clamped at 0 as the Khronos sample viewer's clampedDot does; N.V, which a bumped
// normal can take below zero, then falls to 0 and Vis stays finite (alpha > 0).
// Inputs (glTF 2.0 section 3.9): metallicRoughnessTexture's B = metallic, G = roughness, times
// their factors; occlusion ao = 1 + strength (R - 1), applied to the ambient term only (a
// punctual light's shadowing is not what the map bakes); emissive = emissiveFactor times the
// sRGB emissiveTexture decoded to linear (the host uploads it linear), times
// KHR_materials_emissive_strength (folded into the factor on load).
// roughness is clamped below at 0.045, Filament's MIN_PERCEPTUAL_ROUGHNESS for float32: alpha^2
// then stays a normal float and D finite at N.H = 1.
uniform float u_metallic;
uniform float u_roughness;
uniform vec3 u_emissive;
uniform float u_occlusion_strength;
#ifdef HAS_METALLIC_ROUGHNESS_MAP
uniform sampler2D u_metallic_roughness_map;
#endif
#ifdef HAS_OCCLUSION_MAP
uniform sampler2D u_occlusion_map;
#endif
#ifdef HAS_EMISSIVE_MAP
uniform sampler2D u_emissive_map;
#endif
const float PI = 3.14159265358979;
const float MIN_ROUGHNESS = 0.045;

struct ShadingInputs { vec3 base; float metallic; float alpha; float ao; vec3 emissive; };

// A map's coordinates: the normal map's (uv) under <MAP>_ON_UV, else the base colour's.
ShadingInputs shading_inputs(vec3 base, vec2 uv, vec2 base_uv) {
    float metallic = u_metallic;
    float roughness = u_roughness;
#ifdef HAS_METALLIC_ROUGHNESS_MAP
#ifdef METALLIC_ROUGHNESS_ON_UV
    vec4 mr = texture(u_metallic_roughness_map, uv);
#else
    vec4 mr = texture(u_metallic_roughness_map, base_uv);
#endif
    roughness *= mr.g;
    metallic *= mr.b;
#endif
    float ao = 1.0;
#ifdef HAS_OCCLUSION_MAP
#ifdef OCCLUSION_ON_UV
    ao = 1.0 + u_occlusion_strength * (texture(u_occlusion_map, uv).r - 1.0);
#else
    ao = 1.0 + u_occlusion_strength * (texture(u_occlusion_map, base_uv).r - 1.0);
#endif
#endif
    vec3 emissive = u_emissive;
#ifdef HAS_EMISSIVE_MAP
#ifdef EMISSIVE_ON_UV
    emissive *= texture(u_emissive_map, uv).rgb;
#else
    emissive *= texture(u_emissive_map, base_uv).rgb;
#endif
#endif
    roughness = clamp(roughness, MIN_ROUGHNESS, 1.0);
    return ShadingInputs(base, clamp(metallic, 0.0, 1.0), roughness * roughness, ao, emissive);
}

vec3 ambient_term(ShadingInputs m, float ambient) { return ambient * m.ao * m.base; }

float distribution_ggx(float n_h, float alpha) {
    float a2 = alpha * alpha;
    float d = n_h * n_h * (a2 - 1.0) + 1.0;
    return n_h > 0.0 ? a2 / (PI * d * d) : 0.0;
}

float visibility_smith(float n_l, float n_v, float h_l, float h_v, float alpha) {
    float a2 = alpha * alpha;
    float gl = n_l + sqrt(a2 + (1.0 - a2) * n_l * n_l);
    float gv = n_v + sqrt(a2 + (1.0 - a2) * n_v * n_v);
    return (h_l > 0.0 && h_v > 0.0) ? 1.0 / (gl * gv) : 0.0;
}

vec3 fresnel_schlick(vec3 f0, float v_h) {
    float k = 1.0 - abs(v_h);
    float k2 = k * k;
    return f0 + (1.0 - f0) * (k2 * k2 * k);
}

vec3 direct_term(vec3 n, vec3 l, vec3 h, vec3 v, ShadingInputs m, vec3 radiance) {
    float n_l = max(dot(n, l), 0.0);
    float n_v = max(dot(n, v), 0.0);
    float n_h = dot(n, h);
    float h_l = dot(h, l);
    float h_v = dot(h, v);
    vec3 c_diff = mix(m.base, vec3(0.0), m.metallic);
    vec3 f0 = mix(vec3(0.04), m.base, m.metallic);
    vec3 f = fresnel_schlick(f0, h_v);
    vec3 brdf = (1.0 - f) * c_diff / PI + f * (distribution_ggx(n_h, m.alpha) * visibility_smith(n_l, n_v, h_l, h_v, m.alpha));
    return radiance * brdf * n_l;
}

vec3 finish_shading(ShadingInputs m, vec3 c) { return c + m.emissive; }
