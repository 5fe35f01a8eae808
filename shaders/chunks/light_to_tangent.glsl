// The common light_to_tangent, for a method whose fragment hook defines to_tangent(ts, v): L'' and
// H'' for main(). H is zero when L = -V: then H'' = 0 (no specular), and no method is asked to
// rotate a zero vector (eq. 5 would turn it into a unit one). A method whose L'' and H'' come from
// elsewhere (interpolated per vertex: tbn-vertex, polar-vertex) defines its own instead.
void light_to_tangent(TangentSpace ts, vec3 l, vec3 h, out vec3 l_t, out vec3 h_t) {
    l_t = to_tangent(ts, l);
    h_t = dot(h, h) > 0.0 ? to_tangent(ts, h) : vec3(0.0);
}
