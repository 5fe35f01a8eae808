#version 330 core
// The preview's display pass: one texel per window pixel (texelFetch, no filtering).
// FLOAT_FRAME: the renderer's linear float target -> 8-bit sRGB as image.to_srgb8 does it
// (clamp to 0..1, the sRGB curve, round to a level; alpha <= 0.5 is background).
// DIFF_FRAME: two float targets -> the largest per-channel difference of their 8-bit sRGB
// levels, coloured through a table that image.heatmap filled (no second copy of the ramp).
// BLENDED_FRAME (with FLOAT_FRAME): an MSAA frame resolved, its colour premultiplied by its
// alpha, the covered fraction: blended over the background in linear light, as
// formats/output/frame.frame_srgb8 writes it.
// Otherwise: an 8-bit RGBA picture (the help text, a label), shown as it is.

uniform sampler2D u_image;
uniform ivec2 u_origin;      // lower-left corner of the viewport, in window pixels
#ifdef FLOAT_FRAME
uniform vec3 u_background;   // sRGB 0..1, already a whole number of levels
#endif
#ifdef DIFF_FRAME
uniform sampler2D u_reference;  // the frame u_image is compared with
uniform sampler2D u_colors;     // 257 x 1: the colour of 0..255 levels, then of an uncovered pixel
#endif

out vec4 f_color;

vec3 srgb_levels(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    vec3 s = mix(1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, c * 12.92, lessThanEqual(c, vec3(0.0031308)));
    return floor(s * 255.0 + 0.5);
}

vec3 srgb_to_linear(vec3 s) {
    return mix(pow((s + 0.055) / 1.055, vec3(2.4)), s / 12.92, lessThanEqual(s, vec3(0.04045)));
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy) - u_origin;
    vec4 t = texelFetch(u_image, p, 0);
#if defined(BLENDED_FRAME)
    f_color = vec4(srgb_levels(t.rgb + (1.0 - clamp(t.a, 0.0, 1.0)) * srgb_to_linear(u_background)) / 255.0, 1.0);
#elif defined(FLOAT_FRAME)
    // rounded here, so the 8-bit window buffer stores exactly this level
    f_color = vec4(t.a > 0.5 ? srgb_levels(t.rgb) / 255.0 : u_background, 1.0);
#elif defined(DIFF_FRAME)
    vec4 r = texelFetch(u_reference, p, 0);
    int k = 256;
    if (t.a > 0.5 && r.a > 0.5) {
        vec3 d = abs(srgb_levels(t.rgb) - srgb_levels(r.rgb));
        k = int(max(d.r, max(d.g, d.b)));
    }
    f_color = texelFetch(u_colors, ivec2(k, 0), 0);
#else
    f_color = t;
#endif
}
