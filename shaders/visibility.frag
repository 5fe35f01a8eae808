#version 330 core
// Triangle id and perspective-correct barycentrics, float32 (ids exact below 2^24).

// ALPHA_MASK: the frame's alpha test, so both cover the same pixels.

#include "chunks/alpha_mask.glsl"

uniform int u_first_triangle;  // gl_PrimitiveID counts from 0 in each draw (one per material run)
in vec3 v_bary;
#ifdef ALPHA_MASK
in vec2 v_uv;
#endif
layout(location = 0) out vec4 f_visibility;

void main() {
#ifdef ALPHA_MASK
    if (alpha_masked(v_uv)) {
        discard;
    }
#endif
    f_visibility = vec4(float(gl_PrimitiveID + u_first_triangle), v_bary);
}
