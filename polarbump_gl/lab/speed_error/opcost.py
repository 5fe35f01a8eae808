"""What one shader op costs on this GL: a full-screen microbenchmark per op kind.

Each probe shader sums K independent applications of one op to values that vary per pixel
(so nothing folds), and the cost is (time(op) - time(identity)) / (K * pixels): nanoseconds
of the whole machine per op per pixel. Uniform operands keep Mesa from folding constants.
With the NIR op counts (nir.py) this turns "fewer multiplications" into time, and tells
what dominates a variant's cost (bench.py's profile).
"""

from __future__ import annotations

import statistics
import time

import moderngl
import numpy as np

_VERT = """#version 330 core
in vec2 in_position;
void main() { gl_Position = vec4(in_position, 0.0, 1.0); }
"""
_FRAG = """#version 330 core
uniform float u_mul;   // 1.0001
uniform float u_add;   // 1e-4: spreads the K inputs apart, so nothing is computed once
uniform float u_half;  // 0.5: keeps asin's argument inside [-1, 1]
uniform sampler2D u_table;
out vec4 f_color;
void main() {
    float x = 0.25 + gl_FragCoord.x * 1e-4 + gl_FragCoord.y * 7e-5;
    float acc = 0.0;
%s    f_color = vec4(acc);
}
"""
# op kind -> (GLSL expression of y, kind whose cost the expression adds besides its own op).
# Two shapes of probe, both straight-line code (no loop overhead):
# - throughput: acc += OP(x + u_add * i), K independent ops, minus the identity probe OP(y) = y
#   that has the same scaffolding: the price when the JIT can overlap ops;
# - latency: x = OP(x), K in a dependent chain, minus an empty shader: the price when each op
#   waits for the previous one. A real shader lies between the two.
PROBES = {
    "fmul": ("y * u_mul", None),
    "fadd": ("y + u_mul", None),
    "fsin": ("sin(y)", None),
    "fcos": ("cos(y)", None),
    "frsq": ("inversesqrt(y)", None),
    "fsqrt": ("sqrt(y)", None),
    "fdiv": ("u_mul / y", None),
    "atan2": ("atan(y, u_mul)", None),
    "asin": ("asin(y * u_half)", "fmul"),
    "tex-nearest": ("textureLod(u_table, vec2(y, 0.5), 0.0).r", None),
    "tex-linear": ("textureLod(u_table, vec2(y, 0.5), 0.0).r", None),
    "fddx": ("dFdx(y)", None),
}
CHAIN = 32


def _program(ctx: moderngl.Context, expr: str, k: int, chain: bool = False) -> moderngl.Program:
    if chain:
        body = "".join(f"    x = {expr.replace('y', 'x')};\n" for _ in range(k)) + "    acc = x;\n"
    else:
        body = "".join(f"    acc += {expr.replace('y', f'(x + u_add * {i}.0)')};\n" for i in range(k))
    return ctx.program(vertex_shader=_VERT, fragment_shader=_FRAG % body)


def measure(ctx: moderngl.Context, size=(1920, 1080), rounds: int = 9, progress=None, chain: bool = False) -> dict:
    """{kind: ns per op per pixel}, plus 'base' (ns per pixel of the identity probe);
    chain=True: the latency shape (see PROBES).

    The probes run round-robin, one frame each per round, so a burst of load elsewhere on
    the machine spreads over all of them; each figure is a median over the rounds.
    """
    w, h = size
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype=np.float32).tobytes())
    fbo = ctx.framebuffer(color_attachments=[ctx.texture(size, 4, dtype="f4")])
    table = ctx.texture(
        (256, 1), 2, np.random.default_rng(0).random((1, 256, 2), dtype=np.float32).tobytes(), dtype="f4"
    )
    released = [quad, fbo, table]
    nearest, linear = (moderngl.NEAREST, moderngl.NEAREST), (moderngl.LINEAR, moderngl.LINEAR)
    probes = {"base": ("y", None), **PROBES}
    base_k = 0 if chain else CHAIN
    runs = {}
    try:
        for kind, (expr, _) in probes.items():
            prog = _program(ctx, expr, base_k if kind == "base" else CHAIN, chain)
            vao = ctx.vertex_array(prog, [(quad, "2f", "in_position")])
            released += [prog, vao]
            for name, value in (("u_mul", 1.0001), ("u_add", 1e-4), ("u_half", 0.5), ("u_table", 0)):
                if name in prog:
                    prog[name].value = value
            runs[kind] = (vao, linear if kind == "tex-linear" else nearest, [])

        def frame(kind) -> float:
            vao, filt, _ = runs[kind]
            table.filter = filt
            table.use(0)
            fbo.use()
            ctx.disable(moderngl.DEPTH_TEST)
            start = time.perf_counter()
            vao.render(moderngl.TRIANGLE_STRIP)
            ctx.finish()
            return time.perf_counter() - start

        for kind in runs:  # warm-up: the JIT compiles each probe on first use
            frame(kind)
            frame(kind)
        for r in range(rounds):
            for kind in runs:
                runs[kind][2].append(frame(kind))
            if progress:
                progress(r + 1, rounds)
        med = {k: statistics.median(v[2]) for k, v in runs.items()}
        raw = {k: (med[k] - med["base"]) / (CHAIN * w * h) * 1e9 for k in PROBES}
        costs = {k: max(raw[k] - (raw[extra] if extra else 0.0), 0.0) for k, (_, extra) in PROBES.items()}
        costs["base"] = med["base"] / (w * h) * 1e9
        return costs
    finally:
        for obj in released:
            obj.release()


def model(fragment_ops: dict, costs: dict, table_filter: str = "linear") -> dict[str, float]:
    """ns per pixel, by op kind, of one shader's NIR counts (nir.count) at these costs.

    atan/asin are expansions whose ops nir.count already files under fmul, fadd, ...; they
    are not added again. 'other' (selects, compares, min/max, abs/neg) is costed as fadd.
    The normal-map read is priced as a linear fetch; any further fetches (sine tables) at
    `table_filter`'s price, since a nearest look-up costs a third of a linear one here.
    """
    f = fragment_ops
    tex = costs["tex-linear"] * min(f["tex"], 1) + costs[f"tex-{table_filter}"] * max(f["tex"] - 1, 0)
    return {
        "fmul": f["fmul"] * costs["fmul"],
        "fadd/ffma": (f["fadd"] + f["ffma"]) * costs["fadd"],
        "fsin/fcos": f["fsin_fcos"] * (costs["fsin"] + costs["fcos"]) / 2,
        "frsq/fsqrt": f["frsq_fsqrt"] * (costs["frsq"] + costs["fsqrt"]) / 2,
        "fdiv/frcp": f["fdiv_frcp"] * costs["fdiv"],
        "tex": tex,
        "fddx/fddy": f["fddx_fddy"] * costs["fddx"],
        "other": f["other"] * costs["fadd"],
    }
