// The paper's eq. 5 once the sines and cosines are known, for the variants that do not take
// them from native sin/cos of per-fragment angles (polar-lut: a table; polar-vertex:
// interpolated angles). sc_* = (sin, cos) of alpha_v, of d = beta_v - beta_n, of alpha_n.
// This is the part the paper counts: 6 multiplications and 3 additions per vector.

vec3 polar_rotate(vec2 sc_av, vec2 sc_d, vec2 sc_an) {
    float lyz = sc_d.y * sc_av.y;
    return vec3(sc_av.y * sc_d.x, sc_av.x * sc_an.y - lyz * sc_an.x, sc_av.x * sc_an.x + lyz * sc_an.y);
}
