// glTF alphaMode MASK (ALPHA_MASK): a fragment whose alpha, the base colour's factor times its
// texture's alpha (HAS_ALPHA_MAP, read with the base colour's coordinates), is below the cutoff
// is discarded: no colour, no depth. scene.frag and visibility.frag both test it, so the
// reference's visibility buffer covers exactly the pixels the frame does.
// base_uv(): the base colour's coordinates from the mesh's uv (u_base_uv: glTF
// KHR_texture_transform of a base colour that differs from the normal map's).
#if defined(HAS_BASE_MAP) || defined(HAS_ALPHA_MAP)
uniform mat3 u_base_uv;
vec2 base_uv(vec2 uv) {
    return (u_base_uv * vec3(uv, 1.0)).xy;
}
#endif
#ifdef ALPHA_MASK
uniform float u_alpha;
uniform float u_alpha_cutoff;
#ifdef HAS_ALPHA_MAP
uniform sampler2D u_alpha_map;
#endif
bool alpha_masked(vec2 uv) {
    float a = u_alpha;
#ifdef HAS_ALPHA_MAP
    a *= texture(u_alpha_map, base_uv(uv)).r;
#endif
    return a < u_alpha_cutoff;
}
#endif
