// Eq. 5 in a better-conditioned form (hard case 4, docs/hard_cases.md). The rotation is the paper's,
// v'' = Rx(alpha_n) Ry(beta_n) v, but the angles are carried as their sines and cosines,
// read off N without asin or atan2:
//   sin(alpha_n) = n.y   cos(alpha_n) = length(n.xz)   (sin, cos)(beta_n) = n.xz / length(n.xz)
// and v needs no angles at all: cos(alpha_v) sin(beta_v) = v.x, cos(alpha_v) cos(beta_v) = v.z,
// so eq. 5's sin(d), cos(d) terms (d = beta_v - beta_n) are the angle-difference identities:
//   v''.x = v.x cos(beta_n) - v.z sin(beta_n)
//   lyz   = v.x sin(beta_n) + v.z cos(beta_n)
//   v''.y = v.y cos(alpha_n) - lyz sin(alpha_n)
//   v''.z = v.y sin(alpha_n) + lyz cos(alpha_n)
// Near |v.y| = 1 asin(v.y) loses its argument (float32 rounds 1 - 5e-9 to 1); here every
// component of v keeps its own relative precision. No beta difference is formed, so nothing
// wraps at +-pi. At the pole (n.xz = 0) beta_n is undefined: beta_n = 0 is taken.

vec4 polar_sincos(vec3 n) {  // (sin alpha, cos alpha, sin beta, cos beta) of a unit n
    float cos_a = length(n.xz);
    vec2 b = cos_a > 0.0 ? n.xz / cos_a : vec2(0.0, 1.0);
    return vec4(n.y, cos_a, b);
}

vec3 polar_stable_to_tangent(vec3 v, vec4 sc_n) {
    float x = v.x * sc_n.w - v.z * sc_n.z;
    float lyz = v.x * sc_n.z + v.z * sc_n.w;
    return vec3(x, v.y * sc_n.y - lyz * sc_n.x, v.y * sc_n.x + lyz * sc_n.y);
}
