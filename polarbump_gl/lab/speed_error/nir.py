"""Deterministic shader cost: op counts from Mesa's final NIR.

With MESA_SHADER_CACHE_DISABLE=true MESA_GLSL=dump, Mesa prints the NIR of every shader
it links to stderr, one scalar op per line (`vec1 32 ssa_12 = fmul ssa_3, ssa_4`). A child
process compiles each variant between markers and this module counts the ops by kind:
figures that do not depend on machine noise. Where the driver prints no NIR (not Mesa,
or a Mesa without the dump), `dump` returns None for that variant and callers say so.

    python -m polarbump_gl.lab.speed_error.nir DEFINES [DEFINES ...]   # the child; DEFINES = A,B,C
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from collections import Counter

from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.resources import CHECKOUT_DIR

_BEGIN, _END = "@@polarbump-nir-begin {}@@", "@@polarbump-nir-end {}@@"
_LINE = re.compile(r"^\s*vec\d+ \d+ (ssa_\d+) = (?:\(\w+\))?(\w+)(.*)$")
_CONST = re.compile(r"0x([0-9a-f]{8})")
_OPERAND = re.compile(r"(ssa_\d+)(?:\.([xyzw]+))?")
_NOT_ALU = {"load_const", "deref_var", "intrinsic", "phi", "undefined"}
_MOVES = {"mov", "vec2", "vec3", "vec4"}
_TEXTURE = {"tex", "txb", "txl", "txd", "txf", "txf_ms", "txs", "lod", "tg4", "query_levels"}
# One coefficient that Mesa's nir_atan and nir_asin polynomial expansions each multiply by
# exactly once (nir_builtin_builder.c): counting those multiplies counts the expansions.
_ATAN_COEFF, _ASIN_COEFF = "3f7ffea5", "bcfe31af"  # 0.9999793, -0.0310296

KINDS = (
    "alu",
    "fmul",
    "fadd",
    "ffma",
    "fsin_fcos",
    "frsq_fsqrt",
    "fdiv_frcp",
    "atan",
    "asin",
    "tex",
    "fddx_fddy",
    "other",
)


def count(nir: str) -> dict[str, int]:
    """Op counts of one shader's NIR text (its `impl main { ... }` body).

    alu: every ALU op except moves and vector construction (mov, vecN), which are free
    register renames in practice. atan/asin: expansions, whose own ops are also in the
    fmul/fadd/... columns. other: comparisons, selects, min/max, abs/neg, floor, pow, ...
    """
    consts: dict[str, list[str]] = {}
    ops: Counter = Counter()
    atan = asin = 0
    for line in nir.splitlines():
        m = _LINE.match(line)
        if not m:
            continue
        ssa, op, rest = m.groups()
        if op == "load_const":
            consts[ssa] = _CONST.findall(rest)
            continue
        if op in _TEXTURE:
            ops["tex"] += 1
            continue
        if op in _NOT_ALU or op in _MOVES:
            continue
        ops[op] += 1
        if op == "fmul":
            for name, swz in _OPERAND.findall(rest):
                vals = consts.get(name)
                if vals:
                    v = vals["xyzw".index(swz[0])] if swz and len(vals) > 1 else vals[0]
                    atan += v == _ATAN_COEFF
                    asin += v == _ASIN_COEFF
    out = {k: 0 for k in KINDS}
    out["alu"] = sum(ops.values()) - ops["tex"]
    out["tex"] = ops["tex"]
    out["fmul"] = ops["fmul"]
    out["fadd"] = ops["fadd"] + ops["fsub"]
    out["ffma"] = ops["ffma"]
    out["fsin_fcos"] = ops["fsin"] + ops["fcos"]
    out["frsq_fsqrt"] = ops["frsq"] + ops["fsqrt"]
    out["fdiv_frcp"] = ops["fdiv"] + ops["frcp"]
    out["fddx_fddy"] = sum(v for k, v in ops.items() if k.startswith(("fddx", "fddy")))
    out["atan"], out["asin"] = atan, asin
    named = {"fmul", "fadd", "fsub", "ffma", "fsin", "fcos", "frsq", "fsqrt", "fdiv", "frcp", "tex"}
    out["other"] = sum(v for k, v in ops.items() if k not in named and not k.startswith(("fddx", "fddy")))
    return out


def _shaders(section: str) -> dict[str, str]:
    """{'fragment': main body, 'vertex': main body} of scene.frag/scene.vert in one section."""
    found = {}
    for block in re.split(r"^shader: ", section, flags=re.M)[1:]:
        stage = block.split("\n", 1)[0].strip()
        body = re.search(r"^impl main \{\n(.*?)^\}", block, flags=re.M | re.S)
        if body is None:
            continue
        if stage == "MESA_SHADER_FRAGMENT" and "f_color" in block:
            found["fragment"] = body.group(1)
        elif stage == "MESA_SHADER_VERTEX" and "in_position" in block:
            found["vertex"] = body.group(1)
    return found


def dump(
    variants: list[tuple[str, ...]], backend: str = "auto", timeout: float = 120.0
) -> dict[tuple[str, ...], dict | None]:
    """{defines: {'fragment': counts, 'vertex': counts} or None} for scene.vert/scene.frag."""
    keys = list(dict.fromkeys(tuple(v) for v in variants))
    env = dict(os.environ, MESA_SHADER_CACHE_DISABLE="true", MESA_GLSL="dump")
    cmd = [sys.executable, "-m", "polarbump_gl.lab.speed_error.nir", "--backend", backend] + [",".join(k) for k in keys]
    try:
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout, cwd=str(CHECKOUT_DIR))
    except (OSError, subprocess.TimeoutExpired):
        return {k: None for k in keys}
    if proc.returncode != 0:  # a crash is a bug to see, not "this driver prints no NIR"
        tail = proc.stderr.strip().splitlines()[-1:] or ["(no output)"]
        raise RuntimeError(f"the NIR dump child failed with code {proc.returncode}: {tail[0]}")
    out = {}
    for i, k in enumerate(keys):
        a, b = proc.stderr.find(_BEGIN.format(i)), proc.stderr.find(_END.format(i))
        shaders = _shaders(proc.stderr[a:b]) if 0 <= a < b else {}
        out[k] = {stage: count(text) for stage, text in shaders.items()} if "fragment" in shaders else None
    return out


def _child(argv) -> int:
    """Compile each variant between markers written straight to fd 2, where Mesa writes."""

    backend = "auto"
    if argv[:1] == ["--backend"]:
        backend, argv = argv[1], argv[2:]
    renderer = Renderer(backend=backend)
    for i, spec in enumerate(argv):
        defines = tuple(d for d in spec.split(",") if d)
        os.write(2, (_BEGIN.format(i) + "\n").encode())
        renderer.program(defines)
        renderer.ctx.finish()
        os.write(2, (_END.format(i) + "\n").encode())
    return 0


if __name__ == "__main__":
    raise SystemExit(_child(sys.argv[1:]))
