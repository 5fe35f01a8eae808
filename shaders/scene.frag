#version 330 core
// fragment(): a tangent-space normal map under the scene's lights. Both axes are hooks: the
// method that takes L, H (and V) into tangent space (or, under SHADE_IN_WORLD, the map's normal
// out to world space) is tangent_space(Fragment) and what goes with it, in its own GLSL (the
// include "method"); the shading model (blinn-phong, pbr) is shading_inputs(), ambient_term(),
// direct_term() and finish_shading() in its own (the include "shading"; gl/shaders.py,
// shading/record.py). The lights: chunks/lights.glsl.
// Flags: NO_NORMAL_MAP, HAS_BASE_MAP (base-colour texture), BASE_UV (its own coordinates,
// in_uv_base), WRITE_TANGENT_LIGHT (second output: the first light's L'' for the angular-error
// report), ALPHA_MASK and ALPHA_MAP (glTF alphaMode MASK, chunks/alpha_mask.glsl), DOUBLE_SIDED
// (glTF doubleSided: a back face is shaded with N, T and B negated; negating the whole vec4
// tangent negates B = w cross(N, T) too).

#include "chunks/normal_map.glsl"
#include "chunks/blinn_phong.glsl"
#include "chunks/lights.glsl"
#include "chunks/alpha_mask.glsl"

in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
#ifdef BASE_UV
in vec2 v_uv_base;  // the base colour's own coordinates (scene.vert)
#endif

#include "chunks/fragment.glsl"
#define FRAGMENT_STAGE
#include "method"
#include "shading"

uniform vec3 u_eye;
uniform float u_ambient;
#ifndef NO_NORMAL_MAP
uniform sampler2D u_normal_map;
#endif
#ifdef HAS_BASE_MAP
uniform sampler2D u_base_map;
#else
uniform vec3 u_base_color;
#endif

layout(location = 0) out vec4 f_color;
#ifdef WRITE_TANGENT_LIGHT
layout(location = 1) out vec4 f_light_t;
#endif

void main() {
#ifdef BASE_UV
    vec2 base_uv = v_uv_base;
#else
    vec2 base_uv = v_uv;
#endif
#ifdef ALPHA_MASK
    if (alpha_masked(base_uv)) {
        discard;
    }
#endif
    float face = 1.0;
#ifdef DOUBLE_SIDED
    face = gl_FrontFacing ? 1.0 : -1.0;
#endif
    vec3 n = face * normalize(v_normal);
    vec3 v = normalize(u_eye - v_position);
    TangentSpace ts = tangent_space(Fragment(n, face, v_position, v_uv));
#ifdef NO_NORMAL_MAP
    vec3 n_map = vec3(0.0, 0.0, 1.0);
#else
    vec3 n_map = sample_normal(u_normal_map, v_uv);
#endif
#ifdef HAS_BASE_MAP
    vec3 base = texture(u_base_map, base_uv).rgb;
#else
    vec3 base = u_base_color;
#endif
    ShadingInputs m = shading_inputs(base, v_uv, base_uv);
#ifdef SHADE_IN_WORLD
    vec3 n_world = normal_to_world(ts, n_map);
#endif
    vec3 c = ambient_term(m, u_ambient);
    vec3 l_first = vec3(0.0);  // the first light's L'' (WRITE_TANGENT_LIGHT)
    for (int i = 0; i < LIGHT_COUNT; ++i) {
        vec3 l, radiance;
        light_at(i, v_position, l, radiance);
        vec3 h = halfway(l, v);
#ifdef SHADE_IN_WORLD
        // the tangent-space gate L''.z > 0 is exactly N.L > 0 here (docs/method.md)
        if (dot(n, l) > 0.0) {  // a comparison, not a multiply, so a NaN from an undefined H never leaks
            c += direct_term(n_world, l, h, v, m, radiance);
        }
#ifdef WRITE_TANGENT_LIGHT
        if (i == 0) l_first = to_tangent(ts, l);  // L'' for the angular-error report only
#endif
#else
        vec3 l_t, h_t;
        light_to_tangent(ts, l, h, l_t, h_t);
        if (l_t.z > 0.0) {
            c += direct_term(n_map, l_t, h_t, view_in_tangent(l_t, h_t), m, radiance);
        }
        if (i == 0) l_first = l_t;
#endif
    }
    f_color = vec4(finish_shading(m, c), 1.0);
#ifdef WRITE_TANGENT_LIGHT
    f_light_t = vec4(l_first, 1.0);
#endif
}
