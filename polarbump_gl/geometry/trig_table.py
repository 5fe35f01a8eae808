"""The sine/cosine table of the polar-lut variants (polarbump_gl/methods/polar_lut/polar_lut.glsl).

One row of N texels, RG = (sin, cos) of theta_i = -2pi + 4pi (i + 0.5) / N: the range
[-2pi, 2pi) of d = beta_v - beta_n, as docs/method.md records the tables. The GLSL maps
theta to u = theta / (4pi) + 0.5; the NumPy mirror below reads the same float32 texels the
same way, so the reference shows the table's cost and not a different table.
"""

from __future__ import annotations

from functools import cache

import numpy as np

SIZES = (256, 1024, 4096)
FILTERS = ("nearest", "linear")  # linear = GL_LINEAR (TextureInput filter "bilinear")
SPAN = 4.0 * np.pi


def variant_name(size: int, filter: str) -> str:
    return f"polar-lut{size}-{filter}"


@cache
def table(size: int) -> np.ndarray:
    """(1, size, 2) float32, cached: the renderer keys its texture on the array's identity."""
    theta = -2.0 * np.pi + SPAN * (np.arange(size) + 0.5) / size
    t = np.stack([np.sin(theta), np.cos(theta)], axis=-1)[None].astype(np.float32)
    t.setflags(write=False)
    return t


def lookup(theta: np.ndarray, size: int, filter: str) -> np.ndarray:
    """(..., 2) (sin, cos) as GL reads them: GL_NEAREST or GL_LINEAR with GL_REPEAT, level 0."""
    texels = table(size)[0].astype(np.float64)
    u = np.asarray(theta, dtype=np.float64) / SPAN + 0.5
    if filter == "nearest":
        i = np.floor((u - np.floor(u)) * size).astype(np.int64)
        return texels[np.minimum(i, size - 1)]
    x = u * size - 0.5  # texel centres at (i + 0.5) / size
    x0 = np.floor(x)
    f = (x - x0)[..., None]
    i0 = x0.astype(np.int64) % size
    return texels[i0] * (1.0 - f) + texels[(i0 + 1) % size] * f
