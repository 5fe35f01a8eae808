// What every method's tangent_space() may read besides its own varyings: the face-flipped unit
// normal, the face sign (+1, or -1 on a DOUBLE_SIDED back face), the position and the uv.
struct Fragment { vec3 n; float face; vec3 position; vec2 uv; };
