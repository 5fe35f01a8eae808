#version 330 core
// Triangle id and perspective-correct barycentrics, float32 (ids exact below 2^24).

in vec3 v_bary;
layout(location = 0) out vec4 f_visibility;

void main() {
    f_visibility = vec4(float(gl_PrimitiveID), v_bary);
}
