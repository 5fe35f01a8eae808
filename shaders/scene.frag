#version 330 core
// fragment(): Blinn-Phong with a tangent-space normal map. The method that takes L and H
// into tangent space (or, under SHADE_IN_WORLD, the map's normal out to world space) is chosen
// by a METHOD_* define (chunks/tangent_space_pars.glsl).
// Flags: HAS_<ATTRIBUTE> (a per-vertex attribute from attributes.py, e.g. HAS_TANGENT),
// NO_NORMAL_MAP, HAS_BASE_MAP (base-colour texture), BASE_UV (its own coordinates, in_uv_base),
// WRITE_TANGENT_LIGHT (second output: L'' for the angular-error report), ALPHA_MASK and
// ALPHA_MAP (glTF alphaMode MASK, chunks/alpha_mask_pars.glsl), DOUBLE_SIDED (glTF
// doubleSided: a back face is shaded with N, T and B negated; negating the whole vec4
// tangent negates B = w cross(N, T) too).

#include "chunks/normal_map_pars.glsl"
#include "chunks/blinn_phong_pars.glsl"
#include "chunks/tangent_space_pars.glsl"
#include "chunks/alpha_mask_pars.glsl"

in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
#ifdef BASE_UV
in vec2 v_uv_base;  // the base colour's own coordinates (scene.vert)
#endif
#if defined(HAS_TANGENT) && !defined(METHOD_TBN_VERTEX)
in vec4 v_tangent;
#endif
#ifdef HAS_TWIST
in vec4 v_twist;       // polar-twist: (cos, sin) of the twist in two charts
#endif
#ifdef HAS_HANDEDNESS
in float v_handedness; // and w
#endif
#ifdef HAS_PACKED_TWIST
#ifdef POLAR_ONE_CHART
in vec2 v_polar_twist;  // polar-world: (cos, sin) of the twist on its one chart
#else
in vec4 v_polar_twist;  // polar-world: (cos, sin) of the twist on two charts
#endif
#endif
#ifdef METHOD_TBN_VERTEX
in vec3 v_light_t;      // tbn-vertex: L and H in tangent space, per vertex
in vec3 v_half_t;
#endif
#ifdef METHOD_POLAR_VERTEX
in vec2 v_angles_n;    // polar-vertex: alpha_N, beta_N
in vec4 v_angles_lh;   // xy: alpha_L, beta_L; zw: alpha_H, beta_H
#endif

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
    // each method's tangent_space() takes exactly the inputs it uses
#if defined(METHOD_TBN_VERTEX)
    TangentSpace ts = tangent_space(face * v_light_t, face * v_half_t);  // T, B, N all negate
#elif defined(HAS_TANGENT)
    TangentSpace ts = tangent_space(n, face * v_tangent);
#elif defined(HAS_TWIST)
    TangentSpace ts = tangent_space(n, v_twist, v_handedness);
#elif defined(HAS_PACKED_TWIST)
    TangentSpace ts = tangent_space(n, v_polar_twist);
#elif defined(METHOD_TBN_DERIV)
    TangentSpace ts = tangent_space(n, v_position, v_uv);
#elif defined(METHOD_POLAR_VERTEX)
    TangentSpace ts = tangent_space(v_angles_n, v_angles_lh);
#else
    TangentSpace ts = tangent_space(n);
#endif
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
    // tbn's gate L''.z > 0 is exactly N.L > 0 (chunks/tbn_world_pars.glsl)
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
