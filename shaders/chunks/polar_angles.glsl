// Romaniuk, Romaniuk, Blagodyr 2012, "The method of accelerated bump simulation ... using
// polar coordinates", eq. 5. A unit vector v has alpha = asin(v.y), beta = atan2(v.x, v.z).
// v'' = Rx(alpha_n) Ry(beta_n) v, which takes N to +Z. With d = beta_v - beta_n:
//   v''.x = cos(alpha_v) sin(d)
//   v''.y = sin(alpha_v) cos(alpha_n) - cos(d) cos(alpha_v) sin(alpha_n)
//   v''.z = sin(alpha_v) sin(alpha_n) + cos(d) cos(alpha_v) cos(alpha_n)
// Its implied frame is latitude/longitude around world +Y (docs/method.md).

vec2 polar_angles(vec3 v) {
    return vec2(asin(clamp(v.y, -1.0, 1.0)), atan(v.x, v.z));  // clamp: |y| can round past 1
}

vec3 polar_to_tangent(vec3 v, vec2 angles_n) {
    vec2 angles_v = polar_angles(v);
    float d = angles_v.y - angles_n.y;
    float cos_av = cos(angles_v.x);
    float sin_av = sin(angles_v.x);
    float lyz = cos(d) * cos_av;
    float cos_an = cos(angles_n.x);
    float sin_an = sin(angles_n.x);
    return vec3(cos_av * sin(d), sin_av * cos_an - lyz * sin_an, sin_av * sin_an + lyz * cos_an);
}
