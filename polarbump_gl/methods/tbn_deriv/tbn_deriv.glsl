// tbn-deriv: a tangent frame from screen-space derivatives, with no tangent attribute
// (Schueler 2013, "Normal mapping without precomputed tangents"; three.js and pyrender do
// the same when a mesh has none). Within one triangle p and uv are affine in each other, so
// dp = P_u du + P_v dv holds for the 2x2-quad differences too (helper pixels evaluate the
// same triangle's plane), and Schueler's cotangent vectors are
//   t = cross(dp/dy, n) du/dx + cross(n, dp/dx) du/dy = J cross(P_v, n)   (along grad u)
//   b = cross(dp/dy, n) dv/dx + cross(n, dp/dx) dv/dy = J cross(n, P_u)   (along grad v)
// with J = det d(u,v)/d(x,y); its sign carries mirrored UVs. The frame then goes through
// tbn_frame like an attribute tangent: T re-orthogonalised, B = w cross(N, T), w from b.
#if defined(VERTEX_STAGE)
void method_vertex() {}

#elif defined(FRAGMENT_STAGE)
#include "chunks/tbn_frame.glsl"
mat3 cotangent_frame(vec3 n, vec3 p, vec2 uv) {
    vec3 dp_dx = dFdx(p);
    vec3 dp_dy = dFdy(p);
    vec2 duv_dx = dFdx(uv);
    vec2 duv_dy = dFdy(uv);
    vec3 dp_dy_perp = cross(dp_dy, n);
    vec3 dp_dx_perp = cross(n, dp_dx);
    vec3 t = dp_dy_perp * duv_dx.x + dp_dx_perp * duv_dy.x;
    vec3 b = dp_dy_perp * duv_dx.y + dp_dx_perp * duv_dy.y;
    float w = dot(cross(n, t), b) < 0.0 ? -1.0 : 1.0;
    // |t| scales with pixel size squared; Schueler's 1/max length keeps tbn_frame's
    // degenerate-tangent threshold meaningful at any resolution. 0 -> its fallback.
    float m = max(dot(t, t), dot(b, b));
    return tbn_frame(n, vec4(t * (m > 0.0 ? inversesqrt(m) : 0.0), w));
}
struct TangentSpace { mat3 tbn; };
TangentSpace tangent_space(Fragment f) {
    return TangentSpace(cotangent_frame(f.n, f.position, f.uv));
}
vec3 to_tangent(TangentSpace ts, vec3 v) { return tbn_to_tangent(ts.tbn, v); }
#include "chunks/light_to_tangent.glsl"
#endif
