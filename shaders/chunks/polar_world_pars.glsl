// polar-world: the polar frame turned onto the UV frame (as polar-twist), used the other way
// round: the map's normal is taken OUT to world space, one vector, instead of L and H in, two;
// Blinn-Phong then runs in world space with tbn-world's horizon gate dot(N, L) > 0.
// The polar frame about a unit axis A, written in world space (docs/method.md): the rows of
// eq. 5's rotation are T_p = cross(A, N) / |cross(A, N)| and B_p = cross(N, T_p), so no chart
// matrix, no asin/atan2 and no angle difference is needed. The twist g onto the UV frame, with w:
//   T = cos(g) T_p + sin(g) B_p,   B = w (cos(g) B_p - sin(g) T_p)
//   n_world = (x c - w y s) T_p + (x s + w y c) B_p + z N        (n_map = (x, y, z))
// With C = cross(A, N), D = cross(N, C) (|D| = |C| since N is unit and C is perpendicular to it)
// and the interpolated, unnormalised (c, s) = t, one inversesqrt normalises both at once:
//   n_world = ((x t.x - w y t.y) C + (x t.y + w y t.x) D) / (|C| |t|) + z N.
// The vertex stores ONE float, w (g + TWIST_OFFSET): the handedness folded into its sign, g in
// [-pi, pi] on chart A. scene.vert decodes it and hands the fragment (cos, sin) of the twist in
// each chart. POLAR_ONE_CHART (a mesh whose vertex normals all stay 45 degrees from +-A): chart A
// only. Otherwise two charts, A and A2 perpendicular to it, as polar-twist: a fragment uses the
// chart whose axis is farther from N; chart A2's twist is derived per vertex from chart A's.

const float TWIST_OFFSET = 4.0;  // > pi, so the sign of the stored value is always w's

uniform vec3 u_polar_axis;
#ifdef POLAR_ONE_CHART
#define PolarTwists vec2  // (cos, sin) on chart A: the varying carries nothing else
#else
#define PolarTwists vec4  // xy on chart A, zw on chart A2
uniform vec3 u_polar_axis2;
#endif

// scene.vert: the stored float -> (cos g, sin g, w) on chart A.
vec3 polar_world_decode(float stored) {
    float g = abs(stored) - TWIST_OFFSET;
    return vec3(cos(g), sin(g), stored < 0.0 ? -1.0 : 1.0);
}

// scene.vert: the same UV tangent's twist on the chart about `axis2`, from its twist on `axis`.
vec2 polar_world_rechart(vec3 n, vec2 cs, vec3 axis, vec3 axis2) {
    vec3 t_p = normalize(cross(axis, n));
    vec3 t = cs.x * t_p + cs.y * cross(n, t_p);
    vec3 t_p2 = normalize(cross(axis2, n));
    return vec2(dot(t, t_p2), dot(t, cross(n, t_p2)));
}

struct PolarWorldChart { vec3 axis; vec2 twist; };

// DOUBLE_SIDED back faces: in the polar frame of -N, T_p flips and B_p stays, so g -> -g
// (as polar-twist); w -> -w keeps B = w cross(N, T).
PolarTwists polar_world_back_face(PolarTwists twists) {
#ifdef POLAR_ONE_CHART
    return vec2(twists.x, -twists.y);
#else
    return vec4(twists.x, -twists.y, twists.z, -twists.w);
#endif
}

PolarWorldChart polar_world_chart(vec3 n, PolarTwists twists) {
#ifdef POLAR_ONE_CHART
    return PolarWorldChart(u_polar_axis, twists.xy);
#else
    bool second = abs(dot(n, u_polar_axis)) > abs(dot(n, u_polar_axis2));
    return PolarWorldChart(second ? u_polar_axis2 : u_polar_axis, second ? twists.zw : twists.xy);
#endif
}

// The map's normal out to world space. Where the frame is undefined (N = +-A, or corner twists
// that cancel) the geometric normal is used.
vec3 polar_world_to_world(vec3 n, PolarWorldChart ch, float w, vec3 n_map) {
    vec3 c = cross(ch.axis, n);
    vec3 d = cross(n, c);
    float len2 = dot(c, c) * dot(ch.twist, ch.twist);
    float wy = w * n_map.y;
    float a = n_map.x * ch.twist.x - wy * ch.twist.y;
    float b = n_map.x * ch.twist.y + wy * ch.twist.x;
    return len2 > 1e-12 ? (a * c + b * d) * inversesqrt(len2) + n_map.z * n : n;
}

// L'' for the angular-error output only (WRITE_TANGENT_LIGHT): the inverse of the above.
vec3 polar_world_to_tangent(vec3 n, PolarWorldChart ch, float w, vec3 v) {
    vec3 c = cross(ch.axis, n);
    float len2 = dot(c, c) * dot(ch.twist, ch.twist);
    vec2 p = vec2(dot(c, v), dot(cross(n, c), v)) * (len2 > 1e-12 ? inversesqrt(len2) : 0.0);
    vec2 t = ch.twist;
    return vec3(t.x * p.x + t.y * p.y, w * (t.x * p.y - t.y * p.x), dot(n, v));
}
