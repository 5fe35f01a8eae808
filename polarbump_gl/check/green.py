"""Green channel: OpenGL (+Y up) or DirectX (+Y down), read off the map itself.

A map baked from a surface holds the gradient of a height field h(u, v): its slopes
p = -x/z = dh/du and q = -y/z = dh/dv form a field whose curl dq/du - dp/dv vanishes, under
the convention it was baked in. Read with the other convention, q changes sign and the curl
becomes twice the mixed derivative d2h/dudv, which any detail that is not lined up with the
axes has. So the mean magnitude of the discrete curl is measured under both conventions; the
smaller wins and the ratio is the confidence. Magnitudes, not signed sums: on a tiling map a
flipped map's signed curl sums to zero. Where the ratio is near 1 (flat maps, detail along the
axes only, little detail against 8-bit noise) the answer is "undecided", never a guess.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Ratio of the two mean curl magnitudes from which the map decides. On the corpus of docs/check.md
# (python -m polarbump_gl.lab.check_corpus) maps of fine JPEG noise measured up to 1.12 and the
# lowest right answer was 1.26 (FlightHelmet RubberWoodMat).
DECIDE_RATIO = 1.25
# Fewer 2x2 cells than this (a tiny island, a tiny map) cannot decide.
MIN_CELLS = 64
# The mixed derivative must stand above 8-bit noise: the mean |curl| of the wrong convention must
# exceed the right one's by this much, in slope units per texel. 8-bit quantisation moves a slope
# by up to 2/255 at z = 1, i.e. about 0.008; a tenth of it is well inside the noise of a flat map.
MIN_CURL_GAP = 0.002
# Texels leaning more than ~78 degrees from +Z give slopes past 5: noise there would dominate.
MIN_Z = 0.2


@dataclass
class GreenVerdict:
    verdict: str  # "opengl", "directx" or "undecided"
    ratio: float  # mean |curl| of the losing convention over the winning one (>= 1)
    curl_opengl: float  # mean |curl| read as OpenGL, slope units per texel
    curl_directx: float
    cells: int  # 2x2 cells measured
    why: str  # for "undecided": what the map lacks

    def as_dict(self) -> dict:
        return {
            "verdict": self.verdict,
            "ratio": round(self.ratio, 4),
            "curl_opengl": round(self.curl_opengl, 6),
            "curl_directx": round(self.curl_directx, 6),
            "cells": self.cells,
        }


def slopes(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(p, q, valid) of stored vectors (H, W, 3) = 2t - 1, read as OpenGL (+Y up)."""
    x, y, z = vectors[..., 0], vectors[..., 1], vectors[..., 2]
    valid = z >= MIN_Z * np.sqrt(x * x + y * y + z * z) + 1e-12
    zs = np.where(valid, z, 1.0)
    return -x / zs, -y / zs, valid


def curl_terms(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per 2x2 cell (H-1, W-1): a = dq/di and b = dp/dj (i along u, j down the rows), and the
    cell's validity. Read as OpenGL the curl is a + b; as DirectX (q negated) it is b - a."""
    p, q, valid = slopes(vectors)
    a = 0.5 * ((q[:-1, 1:] - q[:-1, :-1]) + (q[1:, 1:] - q[1:, :-1]))
    b = 0.5 * ((p[1:, :-1] - p[:-1, :-1]) + (p[1:, 1:] - p[:-1, 1:]))
    ok = valid[:-1, :-1] & valid[:-1, 1:] & valid[1:, :-1] & valid[1:, 1:]
    return a, b, ok


def curl_maps(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(|curl| read as OpenGL, |curl| read as DirectX, valid) per 2x2 cell: the heatmaps."""
    a, b, ok = curl_terms(vectors)
    return np.abs(a + b), np.abs(b - a), ok


SCALES = (1, 2, 4)  # texel block sizes tried: JPEG and 8-bit noise fall off with the block, detail less


def _blocks(a: np.ndarray, k: int) -> np.ndarray:
    h, w = a.shape[0] // k * k, a.shape[1] // k * k
    return a[:h, :w].reshape(h // k, k, w // k, k, *a.shape[2:]).mean(axis=(1, 3))


def judge(vectors: np.ndarray, cells_mask: np.ndarray | None = None) -> GreenVerdict:
    """The verdict on stored vectors (H, W, 3) = 2t - 1 (no convention applied), over the 2x2
    cells where cells_mask (H-1, W-1) is True (all when None): at each of SCALES (the texels
    averaged in k x k blocks), the most confident answer."""
    best = None
    for k in SCALES:
        if k > 1 and min(vectors.shape[:2]) < 32 * k:
            break
        m = None
        if cells_mask is not None:
            m = _blocks(np.pad(cells_mask, ((0, 1), (0, 1)), mode="edge").astype(np.float64), k)[:-1, :-1] > 0.99
        v = judge_at(_blocks(vectors, k) if k > 1 else vectors, m)
        if best is None or (v.verdict != "undecided" and (best.verdict == "undecided" or v.ratio > best.ratio)):
            best = v
    assert best is not None
    return best


def judge_at(vectors: np.ndarray, cells_mask: np.ndarray | None = None) -> GreenVerdict:
    """judge at one scale."""
    if vectors.shape[0] < 2 or vectors.shape[1] < 2:
        return GreenVerdict("undecided", 1.0, 0.0, 0.0, 0, "the map is a single row or column")
    gl, dx, ok = curl_maps(vectors)
    if cells_mask is not None:
        ok = ok & cells_mask
    n = int(ok.sum())
    if n < MIN_CELLS:
        return GreenVerdict("undecided", 1.0, 0.0, 0.0, n, f"only {n} cells of texels to read")
    c_gl, c_dx = float(gl[ok].mean()), float(dx[ok].mean())
    lo, hi = min(c_gl, c_dx), max(c_gl, c_dx)
    ratio = hi / lo if lo > 0 else (np.inf if hi > 0 else 1.0)
    if hi - lo < MIN_CURL_GAP:
        return GreenVerdict("undecided", ratio, c_gl, c_dx, n, "too little detail off the axes to tell")
    if ratio < DECIDE_RATIO:
        return GreenVerdict("undecided", ratio, c_gl, c_dx, n, "both conventions fit about as well")
    return GreenVerdict("opengl" if c_gl < c_dx else "directx", ratio, c_gl, c_dx, n, "")
