// polar-safe: the polar frame about a per-mesh axis A instead of world +Y. u_polar_rotation
// takes world to a chart where A is +Y (polar_frame.py picks A least aligned with any vertex
// normal), so the frame's singularity sits at N = +-A, away from every vertex. Within the
// chart it is polar-stable: no asin, no atan2, no beta difference to wrap.
#include "chunks/polar_stable.glsl"

uniform mat3 u_polar_rotation;

vec4 polar_safe_sincos(vec3 n) { return polar_sincos(u_polar_rotation * n); }

vec3 polar_safe_to_tangent(vec3 v, vec4 sc_n) {
    return polar_stable_to_tangent(u_polar_rotation * v, sc_n);
}
