// glTF alphaMode MASK (ALPHA_MASK): a fragment whose alpha, the base colour's factor times its
// texture's alpha (ALPHA_MAP, read at the base colour's coordinates `uv`), is below the
// cutoff is discarded: no colour, no depth. scene.frag and visibility.frag both test it, so
// the reference's visibility buffer covers exactly the pixels the frame does.
#ifdef ALPHA_MASK
uniform float u_alpha;
uniform float u_alpha_cutoff;
#ifdef ALPHA_MAP
uniform sampler2D u_alpha_map;
#endif
bool alpha_masked(vec2 uv) {
    float a = u_alpha;
#ifdef ALPHA_MAP
    a *= texture(u_alpha_map, uv).r;
#endif
    return a < u_alpha_cutoff;
}
#endif
