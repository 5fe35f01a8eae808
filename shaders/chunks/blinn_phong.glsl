// Blinn-Phong in tangent space, the paper's lighting model:
//   I = I_a C + I_l (k_d C max(0, N'.L'') + k_s max(0, N'.H'')^n)
// Light below the geometric horizon (L''.z <= 0; in world space N.L <= 0) adds neither term.

#ifndef BLINN_PHONG_CHUNK  // the host (for halfway) and the blinn-phong model both include it
#define BLINN_PHONG_CHUNK
struct Surface {
    vec3 base;       // C, linear
    float kd;        // k_d
    float ks;        // k_s
    float shininess; // n
};

// H = normalize(L + V); zero when L = -V, where H is undefined (the horizon gate then drops it).
vec3 halfway(vec3 l, vec3 v) {
    vec3 h = l + v;
    float len2 = dot(h, h);
    return len2 > 1e-12 ? h * inversesqrt(len2) : vec3(0.0);
}

// Any space: n, l, h in the same frame; `lit` is the horizon gate.
vec3 blinn_phong_gated(vec3 n, vec3 l, vec3 h, bool lit, Surface s, float intensity, float ambient) {
    vec3 c = ambient * s.base;
    if (lit) {  // a comparison, not a multiply, so a NaN from an undefined H never leaks
        float diffuse = max(dot(n, l), 0.0);
        float specular = pow(max(dot(n, h), 0.0), s.shininess);
        c += intensity * (s.kd * s.base * diffuse + s.ks * specular);
    }
    return c;
}

vec3 blinn_phong(vec3 n_map, vec3 l_t, vec3 h_t, Surface s, float intensity, float ambient) {
    return blinn_phong_gated(n_map, l_t, h_t, l_t.z > 0.0, s, intensity, ambient);
}
#endif
