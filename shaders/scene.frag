#version 330 core
// fragment(): Blinn-Phong with a tangent-space normal map. The method that takes L and H
// into tangent space (or, under SHADE_IN_WORLD, the map's normal out to world space) is its
// fragment hook: tangent_space(Fragment) and what goes with it, in its own GLSL (the include "method": gl/shaders.py).
// Flags: NO_NORMAL_MAP, HAS_BASE_MAP (base-colour texture), BASE_UV (its own coordinates,
// in_uv_base), WRITE_TANGENT_LIGHT (second output: L'' for the angular-error report),
// ALPHA_MASK and ALPHA_MAP (glTF alphaMode MASK, chunks/alpha_mask.glsl), DOUBLE_SIDED
// (glTF doubleSided: a back face is shaded with N, T and B negated; negating the whole vec4
// tangent negates B = w cross(N, T) too).

#include "chunks/normal_map.glsl"
#include "chunks/blinn_phong.glsl"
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

uniform vec3 u_eye;
uniform vec3 u_light_dir;       // unit, towards the light
uniform float u_light_intensity;
uniform float u_ambient;
uniform float u_kd;
uniform float u_ks;
uniform float u_shininess;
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
    vec3 l = u_light_dir;
    vec3 h = halfway(l, normalize(u_eye - v_position));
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
    Surface s = Surface(base, u_kd, u_ks, u_shininess);
#ifdef SHADE_IN_WORLD
    // the tangent-space gate L''.z > 0 is exactly N.L > 0 here (docs/method.md)
    vec3 c = blinn_phong_gated(normal_to_world(ts, n_map), l, h, dot(n, l) > 0.0, s, u_light_intensity, u_ambient);
#else
    vec3 l_t, h_t;
    light_to_tangent(ts, l, h, l_t, h_t);
    vec3 c = blinn_phong(n_map, l_t, h_t, s, u_light_intensity, u_ambient);
#endif
    f_color = vec4(c, 1.0);
#ifdef WRITE_TANGENT_LIGHT
#ifdef SHADE_IN_WORLD
    vec3 l_t = to_tangent(ts, l);  // L'' for the angular-error report only
#endif
    f_light_t = vec4(l_t, 1.0);
#endif
}
