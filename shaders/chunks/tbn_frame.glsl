// Classic normal mapping, the paper's eq. 1: L'' = normalize(transpose(TBN) L).
// T is re-orthogonalised against the interpolated N; B = w cross(N, T) (MikkTSpace).

vec3 any_perpendicular(vec3 n) {
    vec3 a = abs(n.x) <= abs(n.y) && abs(n.x) <= abs(n.z) ? vec3(1.0, 0.0, 0.0)
           : (abs(n.y) <= abs(n.z) ? vec3(0.0, 1.0, 0.0) : vec3(0.0, 0.0, 1.0));
    return normalize(a - n * dot(n, a));
}

mat3 tbn_frame(vec3 n, vec4 tangent) {
    vec3 t = tangent.xyz - n * dot(n, tangent.xyz);
    float len2 = dot(t, t);
    t = len2 > 1e-12 ? t * inversesqrt(len2) : any_perpendicular(n);
    vec3 b = tangent.w * cross(n, t);
    return mat3(t, b, n);
}

vec3 tbn_to_tangent(mat3 tbn, vec3 v) {
    return normalize(v * tbn);  // v * M == transpose(M) * v: (T.v, B.v, N.v)
}
