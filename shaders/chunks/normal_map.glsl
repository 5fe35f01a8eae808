// The normal map holds unit tangent-space normals, decoded on the CPU (n = 2t - 1, scaled,
// green convention applied). Filtering shortens them, so renormalise; a texel average that
// cancels out falls back to the flat normal.
vec3 sample_normal(sampler2D map, vec2 uv) {
    vec3 n = texture(map, uv).xyz;
    float len2 = dot(n, n);
    return len2 > 1e-12 ? n * inversesqrt(len2) : vec3(0.0, 0.0, 1.0);
}
