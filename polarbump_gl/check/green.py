"""Green channel: OpenGL (+Y up) or DirectX (+Y down), read off the map itself.

A map baked from a surface holds the gradient of a height field h(u, v): its slopes
p = -x/z = dh/du and q = -y/z = dh/dv form a field whose curl dq/du - dp/dv vanishes, under
the convention it was baked in. Read with the other convention, q changes sign and the curl
becomes twice the mixed derivative d2h/dudv, which any detail that is not lined up with the
axes has. So the magnitude of the curl is measured under both conventions; the smaller wins and
the ratio is the confidence. Magnitudes, not signed sums: on a tiling map a flipped map's signed
curl sums to zero.

The curl is measured in the Fourier domain, one octave band of frequencies at a time: the
energies of the two conventions' curls differ by the cross term Re(conj(P) Q) wu wv, so the
band's agreement F (+1 OpenGL, -1 DirectX, the ratio (1 + F) / (1 - F)) is that term with each
derivative's factor reduced to its sign, which makes it blind to the difference stencil the
baker used (Sobel, central or forward differences) and to noise that p and q share. Bands keep
JPEG noise at the finest scale from outvoting the detail, and a map whose scales disagree (a
bake of a mesh with detail of another origin on top) is not forced. Where no band speaks (flat
maps, detail along the axes only, little detail against 8-bit noise) or bands disagree, the
answer is "undecided", never a guess. The spatial 2x2-cell curl (curl_maps) draws the pictures.
"""

from __future__ import annotations

from dataclasses import dataclass
from statistics import NormalDist

import numpy as np

# Fewer 2x2 cells than this (a tiny island, a tiny map) cannot decide.
MIN_CELLS = 64
# Texels leaning more than ~78 degrees from +Z give slopes past 5: noise there would dominate.
MIN_Z = 0.2


@dataclass
class GreenVerdict:
    verdict: str  # "opengl", "directx" or "undecided"
    ratio: float  # curl energy of the losing convention over the winning one's (>= 1)
    curl_opengl: float  # RMS curl read as OpenGL, relative to the map's detail (0 to sqrt 2)
    curl_directx: float
    cells: int  # 2x2 cells measured
    why: str  # for "undecided": what the map lacks
    witness: str = "curl"  # what decided: "curl", or "smoothing" on a mesh (smoothing.py) where the curl could not

    def as_dict(self) -> dict:
        return {
            "verdict": self.verdict,
            "witness": self.witness,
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


# Tiles the map is read in: bounded memory on 8K maps; the coarsest band still holds about 34
# frequencies of a full tile (136 over a 1024^2 map).
TILE = 512
# Octave bands of the spatial frequency, in units of Nyquist (|w| / pi): each its own reading, so that
# JPEG noise at the finest scale and a baker's difference stencil cannot outvote the detail.
BANDS = tuple((2.0 ** -(k + 1), 2.0**-k if k else 2.0) for k in range(6))  # 1/2 up, down to 1/64-1/32
# A band speaks when its agreement F (+1 OpenGL, -1 DirectX) reaches this, a curl energy ratio of
# (1 + F) / (1 - F) = 1.5: set on the first 48 maps of docs/check.md's corpus, then read on 86 more.
DECIDE_F = 0.2
# ... and stands this many standard errors above zero: F of unrelated p and q falls off as
# 1/sqrt(frequencies), so a band of a small island needs more agreement.
MIN_SIGMA = 3.0
AXIS_BINS = 2  # frequencies this close to either axis (in bins) are left out: see band_agreement
MIN_BAND_BINS = 32  # fewer frequencies than this in a band say nothing


def _tiles(n: int) -> list[tuple[int, int]]:
    if n <= TILE:
        return [(0, n)]
    k = -(-n // TILE)
    edges = np.linspace(0, n, k + 1).astype(int)
    return list(zip(edges[:-1], edges[1:]))


def band_agreement(vectors: np.ndarray, mask: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per band of BANDS: (cross, weight, bins), bins the band's independent frequencies (each tile's
    count times the share of its texels the mask keeps). F = cross / weight is the agreement of the map's
    mixed derivatives: dp/dv against dq/du in the Fourier domain, Re(conj(P) Q') sgn(wu wv) summed
    with weights |P||Q| (Q' the slope along the rows, read as OpenGL). A gradient field gives +1
    read as OpenGL and -1 read as DirectX, whatever difference stencil baked it (only the sign of
    each derivative's factor enters); unrelated p and q give 0. It is the normalised difference of
    the spectral curl energies under the two conventions: their ratio is (1 + F) / (1 - F)."""
    p, q, valid = slopes(vectors)
    if mask is not None:
        valid = valid & mask
    cross, weight, bins = np.zeros(len(BANDS)), np.zeros(len(BANDS)), np.zeros(len(BANDS))
    for j0, j1 in _tiles(p.shape[0]):
        for i0, i1 in _tiles(p.shape[1]):
            m = valid[j0:j1, i0:i1]
            h, w = m.shape
            if m.sum() < MIN_CELLS or h < 4 or w < 4:
                continue
            win = np.outer(np.hanning(h), np.hanning(w)) * m
            pt, qt = p[j0:j1, i0:i1], q[j0:j1, i0:i1]
            big_p = np.fft.rfft2((pt - pt[m].mean()) * win)
            big_q = np.fft.rfft2(-(qt - qt[m].mean()) * win)  # the slope down the rows, read as OpenGL
            fj = np.fft.fftfreq(h)[:, None] * 2.0
            fi = np.fft.rfftfreq(w)[None, :] * 2.0
            s = np.sign(fi * fj)
            # the Hann window smears detail along an axis over 2 bins each side, with no sign to its
            # mixed derivative: those bins are left out
            s[(np.abs(fj) * h <= 2 * AXIS_BINS) | (np.abs(fi) * w <= 2 * AXIS_BINS)] = 0
            c = (np.conj(big_p) * big_q).real * s
            g = np.abs(big_p) * np.abs(big_q)
            r = np.hypot(fi, fj)
            for b, (lo, hi) in enumerate(BANDS):
                sel = (r >= lo) & (r < hi) & (s != 0)
                cross[b] += c[sel].sum()
                weight[b] += g[sel].sum()
                # independent frequencies: a tile the mask keeps a share of holds that share of them
                # (a sparse island's bounding box would overstate its evidence)
                bins[b] += sel.sum() * m.mean()
    return cross, weight, bins


def cell_texels(cells: np.ndarray) -> np.ndarray:
    """(H, W) bool: the texels of 2x2 cells (H-1, W-1), each cell's two diagonal corners (across
    a region of cells, all four)."""
    out = np.zeros((cells.shape[0] + 1, cells.shape[1] + 1), dtype=bool)
    out[:-1, :-1] |= cells
    out[1:, 1:] |= cells
    return out


def family_sigma(readings: int, error: float = 0.01) -> float:
    """The standard errors a band must stand above zero when `readings` maps (islands) are judged
    together, so that all their bands together speak by chance with probability `error`
    (Bonferroni over len(BANDS) bands each, two-sided): 3.3 for 2 islands, 4.2 for 64."""
    return max(MIN_SIGMA, NormalDist().inv_cdf(1.0 - error / (2.0 * len(BANDS) * max(readings, 1))))


def judge(vectors: np.ndarray, cells_mask: np.ndarray | None = None, min_sigma: float = MIN_SIGMA) -> GreenVerdict:
    """The verdict on stored vectors (H, W, 3) = 2t - 1 (no convention applied), over the texels
    of the 2x2 cells where cells_mask (H-1, W-1) is True (all when None). Each band of BANDS that
    speaks (|F| >= DECIDE_F, min_sigma standard errors) votes; the map decides when every band that
    speaks agrees, and is "undecided" when none speaks or they disagree."""
    if vectors.shape[0] < 2 or vectors.shape[1] < 2:
        return GreenVerdict("undecided", 1.0, 0.0, 0.0, 0, "the map is a single row or column")
    mask = None if cells_mask is None else cell_texels(cells_mask)
    n = int(cells_mask.sum()) if cells_mask is not None else (vectors.shape[0] - 1) * (vectors.shape[1] - 1)
    if n < MIN_CELLS:
        return GreenVerdict("undecided", 1.0, 0.0, 0.0, n, f"only {n} cells of texels to read")
    cross, weight, bins = band_agreement(vectors, mask)
    f = np.divide(cross, weight, out=np.zeros_like(cross), where=weight > 0)
    # F of unrelated p and q: a mean of `bins` terms of random sign, standard error 1/sqrt(bins)
    se = 1.0 / np.sqrt(np.maximum(bins, 1))
    speaks = (bins >= MIN_BAND_BINS) & (np.abs(f) >= DECIDE_F) & (np.abs(f) >= min_sigma * se)
    total = float(cross[speaks].sum() / weight[speaks].sum()) if speaks.any() else 0.0
    if not speaks.any():
        f_all = float(cross.sum() / weight.sum()) if weight.sum() > 0 else 0.0
        return _verdict("undecided", f_all, n, "too little detail off the axes to tell")
    if len(set(np.sign(f[speaks]))) > 1:
        bands = ", ".join(f"{f[b]:+.2f}" for b in np.flatnonzero(speaks))
        return _verdict("undecided", total, n, f"its scales disagree (band agreements {bands})")
    return _verdict("opengl" if total > 0 else "directx", total, n, "")


def _verdict(verdict: str, f: float, n: int, why: str) -> GreenVerdict:
    """curl_opengl and curl_directx are the spectral curl energies, as RMS, of the bands that spoke
    (all bands when none did), relative to the map's detail: sqrt(1 - F) and sqrt(1 + F)."""
    f = float(np.clip(f, -0.9999, 0.9999))
    c_gl, c_dx = np.sqrt(1.0 - f), np.sqrt(1.0 + f)
    ratio = max(c_gl, c_dx) ** 2 / min(c_gl, c_dx) ** 2
    return GreenVerdict(verdict, float(ratio), float(c_gl), float(c_dx), n, why)
