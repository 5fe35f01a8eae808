"""sRGB, the one place it is defined: the transfer functions, the table of the 256 8-bit levels'
linear values (maps' decode, the float64 reference and the mipmaps of sRGB textures read it), and
the level edges that the 8-bit encoder of frames (output/frame.encode_srgb8) compares against."""

from __future__ import annotations

import numpy as np


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


SRGB8_LINEAR = srgb_to_linear(np.arange(256) / 255.0)  # float64 linear value of each 8-bit level
# How far a GPU's decode of an sRGB8 texel may be from the formula: llvmpipe's is a polynomial,
# measured within 0.0012 (0.34 of an 8-bit output level; every level still encodes back to
# itself); a hardware table is exact. Far inside the regression tests' 2/255 (metrics.TOLERANCE).
SRGB_DECODE_TOLERANCE = 1.5e-3

# The linear value at which each 8-bit sRGB level k = 1..255 starts: rint(srgb(c) * 255) is
# the number of edges <= c. A table over 2**16 equal cells of [0, 1] gives the level at each
# cell's start; the narrowest gap between edges (1 / (255 * 12.92) = 3e-4, near black) is wider
# than a cell (1.5e-5), so at most one edge lies inside a cell and one comparison finishes the
# count: the same levels as a binary search over the edges, in two table look-ups.
SRGB8_EDGES = srgb_to_linear((np.arange(1, 256) - 0.5) / 255.0)
ENCODE_CELLS = 1 << 16
CELL_LEVEL = np.searchsorted(SRGB8_EDGES, np.arange(ENCODE_CELLS) / ENCODE_CELLS, side="right").astype(np.uint8)
NEXT_EDGE = np.append(SRGB8_EDGES, np.inf)  # NEXT_EDGE[k]: where level k + 1 starts
# the same edges for float32 input: the smallest float32 >= each edge, so c >= it iff c >= the edge
NEXT_EDGE32 = NEXT_EDGE.astype(np.float32)
NEXT_EDGE32 = np.where(NEXT_EDGE32 < NEXT_EDGE, np.nextafter(NEXT_EDGE32, np.float32(np.inf)), NEXT_EDGE32)
