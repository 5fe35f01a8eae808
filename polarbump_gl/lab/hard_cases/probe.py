"""The GL probe: a GLSL expression run over rows of float32 inputs, one fragment per row, with
the same chunks scene.frag includes, so the exact inputs a case needs (N exactly +Y, L = -V)
reach the GL code as they are."""

from __future__ import annotations

import re

import moderngl
import numpy as np

from polarbump_gl.geometry.polar_frame import polar_axis, twist_in_chart
from polarbump_gl.gl import shaders
from polarbump_gl.gl.renderer import Renderer, set_uniforms
from polarbump_gl.lab.method_roles import PAPER_TBN, SAFE_POLAR, TWIST_POLAR
from polarbump_gl.methods.registry import get_method
from polarbump_gl.scene.mesh import Mesh

_PROBE_VERT = """#version 330 core
void main() {  // one triangle covering the viewport
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""
_PROBE_CHUNKS = (
    '#include "chunks/normal_map.glsl"\n#include "chunks/blinn_phong.glsl"\n'
    '#include "chunks/fragment.glsl"\n#define FRAGMENT_STAGE\n#include "method"\n'
)
_VARYING = re.compile(r"^in (\w+ \w+;)", re.M)  # a fragment hook's varying: a global here, set per row
_ZERO_FRAGMENT = "Fragment(n, 1.0, vec3(0.0), vec2(0.0))"  # a front face; no case's method reads position or uv
# probe_space(...): the method's fragment hook on a probe row, its varyings set from the arguments
_PROBE_SPACE = {
    PAPER_TBN: f"TangentSpace probe_space(vec3 n, vec4 t) {{ v_tangent = t; return tangent_space({_ZERO_FRAGMENT}); }}",
    TWIST_POLAR: (
        "TangentSpace probe_space(vec3 n, vec4 twists, float w) {\n"
        f"    v_twist = twists; v_handedness = w; return tangent_space({_ZERO_FRAGMENT});\n}}"
    ),
}
_PROBE_SPACE_N = f"TangentSpace probe_space(vec3 n) {{ return tangent_space({_ZERO_FRAGMENT}); }}"


def probe(
    renderer: Renderer, method: str, expr: str, inputs: list, uniforms: dict | None = None, helper: str = ""
) -> np.ndarray:
    """(P, 4) float32: `expr` (a vec4 GLSL expression over in0, in1, ... (vec4 each)) for
    every row of `inputs` (arrays of P rows, up to 4 columns), compiled with `method`'s
    defines after the chunks scene.frag includes, then probe_space(n, ...) (the method's fragment
    hook on one row) and `helper` (GLSL functions).
    `uniforms`: values for the chunks' uniforms (u_polar_rotation, ...)."""
    m = get_method(method)
    ctx = renderer.ctx
    n = len(inputs[0])
    w = min(n, 4096)
    h = -(-n // w)
    text = "#version 330 core\n" + "".join(f"#define {d}\n" for d in m.defines)
    chunks = shaders.expand_includes(_PROBE_CHUNKS, m.defines, "probe")
    text += _VARYING.sub(r"\1", chunks) + _PROBE_SPACE.get(method, _PROBE_SPACE_N) + "\n" + helper + "\n"
    text += "".join(f"uniform sampler2D u_in{k};\n" for k in range(len(inputs)))
    text += "out vec4 f_out;\nvoid main() {\n    ivec2 p = ivec2(gl_FragCoord.xy);\n"
    text += "".join(f"    vec4 in{k} = texelFetch(u_in{k}, p, 0);\n" for k in range(len(inputs)))
    text += f"    f_out = {expr};\n}}\n"
    prog = ctx.program(vertex_shader=_PROBE_VERT, fragment_shader=text)
    textures = []
    try:
        for k, a in enumerate(inputs):
            a = np.asarray(a, dtype=np.float32).reshape(n, -1)
            rows = np.zeros((w * h, 4), np.float32)
            rows[:n, : a.shape[1]] = a
            tex = ctx.texture((w, h), 4, rows.tobytes(), dtype="f4")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.use(k)
            textures.append(tex)
        values = {f"u_in{k}": k for k in range(len(inputs))}
        values.update(uniforms or {})
        set_uniforms(prog, values)
        target = ctx.texture((w, h), 4, dtype="f4")
        fbo = ctx.framebuffer(color_attachments=[target])
        fbo.use()
        fbo.clear()
        vao = ctx.vertex_array(prog, [])
        vao.render(moderngl.TRIANGLES, vertices=3)
        out = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).reshape(-1, 4)[:n].copy()
        vao.release()
        fbo.release()
        target.release()
    finally:
        for tex in textures:
            tex.release()
        prog.release()
    return out


def probe_to_tangent(renderer, method: str, n, v, mesh: Mesh | None = None, tangent=None) -> np.ndarray:
    """(P, 3) float32 to_tangent(probe_space(n, ...), v) in GLSL. polar-safe/-twist use the
    axes of `mesh`; tbn takes `tangent` (P, 4); polar-twist takes the twist of `tangent`."""
    uniforms = {}
    if mesh is not None and method in (SAFE_POLAR, TWIST_POLAR):
        ax = polar_axis(mesh)
        uniforms = {"u_polar_rotation": ax.rotation, "u_polar_rotation2": ax.rotation2}
    if method == PAPER_TBN:
        return probe(
            renderer, method, "vec4(to_tangent(probe_space(in0.xyz, in2), in1.xyz), 0.0)", [n, v, tangent], uniforms
        )[:, :3]
    if method == TWIST_POLAR:
        ax = polar_axis(mesh)
        tw = np.hstack(
            [
                twist_in_chart(np.asarray(n, float), tangent, ax.rotation),
                twist_in_chart(np.asarray(n, float), tangent, ax.rotation2),
            ]
        )
        return probe(
            renderer,
            method,
            "vec4(to_tangent(probe_space(in0.xyz, in2, in1.w), in1.xyz), 0.0)",
            [n, np.column_stack([v, tangent[:, 3]]), tw],
            uniforms,
        )[:, :3]
    return probe(renderer, method, "vec4(to_tangent(probe_space(in0.xyz), in1.xyz), 0.0)", [n, v], uniforms)[:, :3]
