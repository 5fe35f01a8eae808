// Punctual lights, KHR_lights_punctual (the extension's README: "Punctual light types",
// "Range Property", "Inner and Outer Cone Angles"), at world position p:
//   directional: L = -d (uploaded as L), radiance = colour * intensity (lux)
//   point:       L = (q - p) / |q - p|, radiance = colour * intensity (candela) * w / |q - p|^2,
//                w = clamp(1 - (|q - p| / range)^4, 0, 1), the recommended window (no range: w = 1)
//   spot:        the point light's, times clamp(dot(d, -L) * scale + offset, 0, 1)^2 with
//                scale = 1 / max(0.001, cos(inner) - cos(outer)), offset = -cos(outer) * scale
// (d: the way the light shines, its node's -Z). At most scene/light.py's MAX_LIGHTS in one pass.
// The variant counts each kind (gl/lights.py light_defines; lights come directional, then point,
// then spot): the loop over LIGHT_COUNT unrolls and light i's kind is known at compile time. A
// variant without the counts (render.py isa's default) draws the paper's one directional light.
#ifndef DIRECTIONAL_LIGHTS
#define DIRECTIONAL_LIGHTS 1
#define POINT_LIGHTS 0
#define SPOT_LIGHTS 0
#endif
#define LIGHT_COUNT (DIRECTIONAL_LIGHTS + POINT_LIGHTS + SPOT_LIGHTS)
uniform vec4 u_light_position[LIGHT_COUNT];  // xyz: q; w: 0 directional, 1 point, 2 spot
uniform vec3 u_light_vector[LIGHT_COUNT];    // directional: L; spot: d
uniform vec3 u_light_radiance[LIGHT_COUNT];  // colour times intensity
uniform vec3 u_light_falloff[LIGHT_COUNT];   // 1 / range (0: none), spot scale, spot offset

void light_at(int i, vec3 p, out vec3 l, out vec3 radiance) {
    vec4 q = u_light_position[i];
    if (i < DIRECTIONAL_LIGHTS) {
        l = u_light_vector[i];
        radiance = u_light_radiance[i];
        return;
    }
    vec3 d = q.xyz - p;
    float dist2 = max(dot(d, d), 1e-12);  // a light on the surface: finite, if bright
    l = d * inversesqrt(dist2);
    vec3 falloff = u_light_falloff[i];
    float r2 = dist2 * falloff.x * falloff.x;  // (|q - p| / range)^2
    float attenuation = clamp(1.0 - r2 * r2, 0.0, 1.0) / dist2;
    if (i >= DIRECTIONAL_LIGHTS + POINT_LIGHTS) {
        float a = clamp(dot(u_light_vector[i], -l) * falloff.y + falloff.z, 0.0, 1.0);
        attenuation *= a * a;
    }
    radiance = u_light_radiance[i] * attenuation;
}

// V in the frame of L'' and H'': V = 2 (L.H) H - L, the reflection of L about H = normalize(L + V),
// exact for unit vectors, so every tangent-space method (vertex-lit ones too) gives pbr its N.V
// from what it already takes into tangent space. H'' = 0 (L = -V) gives V'' = -L''.
vec3 view_in_tangent(vec3 l_t, vec3 h_t) {
    return dot(h_t, h_t) > 0.0 ? 2.0 * dot(l_t, h_t) * h_t - l_t : -l_t;
}
