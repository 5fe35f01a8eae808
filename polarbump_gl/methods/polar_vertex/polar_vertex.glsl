// polar-vertex: the angles of N, L and H are computed per vertex (its vertex hook in
// chunks/method_vertex_pars.glsl) and interpolated; per fragment only sin/cos and eq. 5 remain.
// Interpolated angles are not the angles of the interpolated vectors, and beta jumps by 2pi
// on a triangle that straddles beta = +-pi (direction -Z): both are this variant's method
// error, left in on purpose and measured by the benchmark.

vec3 polar_angles_to_tangent(vec2 angles_v, vec2 angles_n) {
    return polar_rotate(vec2(sin(angles_v.x), cos(angles_v.x)),
                        vec2(sin(angles_v.y - angles_n.y), cos(angles_v.y - angles_n.y)),
                        vec2(sin(angles_n.x), cos(angles_n.x)));
}
