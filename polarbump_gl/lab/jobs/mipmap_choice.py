"""The mipmap choice, measured in a fresh process (the blit compile is once per process):

    python -m polarbump_gl.lab.jobs.mipmap_choice

prints one JSON line: for a 256^2 map (the default scene's size) and then 4096^2 ones (float32 and
8-bit sRGB), the
seconds of glGenerateMipmap on a first map (for the 256^2 one the first call in the process,
when llvmpipe compiles its blit shader), on a second map of the same size, and of gl/mipmaps.py's
CPU pyramid and level upload, each after the same level-0 upload; and the largest difference
between GL's levels and the CPU's.
"""

from __future__ import annotations

import functools
import json
import sys
import time

import numpy as np

from polarbump_gl.formats.output.frame import encode_srgb8
from polarbump_gl.gl.mipmaps import SRGB8_TO_LINEAR, build_float_mipmaps, build_srgb_mipmaps, pyramid, srgb_texture
from polarbump_gl.gl.renderer import Renderer, upload_texture


def _timed(ctx, fn) -> float:
    ctx.finish()
    start = time.perf_counter()
    fn()
    ctx.finish()
    return time.perf_counter() - start


def _levels_gl(tex, side: int, c: int, dtype, levels: int) -> list[np.ndarray]:
    """Levels 1 .. levels of tex as GL built them, row 0 = top."""
    return [
        np.frombuffer(tex.read(level=k, alignment=1), dtype).reshape(side >> k, side >> k, c)[::-1]
        for k in range(1, levels + 1)
    ]


def measure() -> dict:
    """{map: {seconds...}}: the 256^2 map first, so its first call is the process's first; then
    4096^2 float32 (a normal map) and 4096^2 8-bit sRGB (a colour map, levels compared in 8-bit
    levels on levels 1-3)."""
    ctx = Renderer().ctx
    out = {}
    for side, kind in ((256, "float32"), (4096, "float32"), (4096, "sRGB 8-bit")):
        rng = np.random.default_rng(side)
        if kind == "float32":
            a = rng.random((side, side, 3), dtype=np.float32)
            gl_first, gl_again, cpu = (upload_texture(ctx, a) for _ in range(3))
            build_cpu = functools.partial(build_float_mipmaps, cpu, a)
            ours, dtype = pyramid(a), np.float32
        else:
            a = rng.integers(0, 256, (side, side, 3), dtype=np.uint8)
            gl_first, gl_again, cpu = (srgb_texture(ctx, a) for _ in range(3))
            build_cpu = functools.partial(build_srgb_mipmaps, cpu, a)
            ours, dtype = [encode_srgb8(lv) for lv in pyramid(a, SRGB8_TO_LINEAR.__getitem__)[:3]], np.uint8
        row = {
            "gl_first_s": _timed(ctx, gl_first.build_mipmaps),
            "gl_again_s": _timed(ctx, gl_again.build_mipmaps),
            "cpu_s": _timed(ctx, build_cpu),
        }
        theirs = _levels_gl(gl_again, side, 3, dtype, len(ours))
        row["max_level_difference"] = max(
            float(np.abs(t.astype(np.float64) - o.astype(np.float64)).max()) for t, o in zip(theirs, ours)
        )
        out[f"{side}^2 {kind}"] = row
        for t in (gl_first, gl_again, cpu):
            t.release()
    return out


if __name__ == "__main__":
    print(json.dumps(measure()))
    sys.exit(0)
