"""The mipmap choice, measured in a fresh process (the blit compile is once per process):

    python -m polarbump_gl.lab.jobs.mipmap_choice

prints one JSON line: for a 256^2 map (the default scene's size) and then a 4096^2 one, the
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

from polarbump_gl.gl.mipmaps import build_float_mipmaps, pyramid
from polarbump_gl.gl.renderer import Renderer, upload_texture


def _timed(ctx, fn) -> float:
    ctx.finish()
    start = time.perf_counter()
    fn()
    ctx.finish()
    return time.perf_counter() - start


def measure() -> dict:
    """{side: {seconds...}}: the 256^2 map first, so its first call is the process's first."""
    ctx = Renderer().ctx
    out = {}
    for side in (256, 4096):
        a = np.random.default_rng(side).random((side, side, 3), dtype=np.float32)
        gl_first, gl_again, cpu = (upload_texture(ctx, a) for _ in range(3))
        row = {
            "gl_first_s": _timed(ctx, gl_first.build_mipmaps),
            "gl_again_s": _timed(ctx, gl_again.build_mipmaps),
            "cpu_s": _timed(ctx, functools.partial(build_float_mipmaps, cpu, a)),
        }
        diff = 0.0
        for k, level in enumerate(pyramid(a), start=1):  # GL's levels read back, against ours
            h, w = level.shape[:2]
            theirs = np.frombuffer(gl_again.read(level=k), np.float32).reshape(h, w, 3)[::-1]
            diff = max(diff, float(np.abs(theirs - level).max()))
        row["max_level_difference"] = diff
        out[str(side)] = row
        for t in (gl_first, gl_again, cpu):
            t.release()
    return out


if __name__ == "__main__":
    print(json.dumps(measure()))
    sys.exit(0)
