"""The corpus's declared conventions against the ambient-occlusion maps shipped beside them:

    python -m polarbump_gl.lab.occlusion_audit docs/data/check_corpus.tsv GITDIRS

A cavity is dark in an occlusion map, and a cavity is where the height's Laplacian d2h/du2 + d2h/dv2
is positive. A normal map gives the two terms apart: dp/du from red and dq/dv from green, with
p = -x/z, q = -y/z read as OpenGL (v up). Red's term is the control: where the set's occlusion
follows it (r <= -MIN_R), the map and the occlusion are of one surface, and the sign of green's term
gives the convention (negative: OpenGL, cavities along v dark as they are along u; positive:
DirectX). Each term is read at four octave scales (a difference of Gaussians), at the scale where the
control is strongest. For every row whose name declares its convention and whose repository holds an
occlusion map beside it (`_ao`/`AmbientOcclusion`, else the red channel of a Poly Haven `_arm` map),
this prints both correlations and what they say:

- "agrees" or "contradicts": the control holds and green's term has the declared sign or the other;
- "silent": the control is weak (an occlusion of the model's shape only, which holds none of the
  map's detail, as Poly Haven models' ARM maps do), or green's term is (detail along one axis).

No green-channel detector is involved: like height_audit.py, this checks the labels, where the
detector cannot say as well as where it can.
"""

from __future__ import annotations

import io
import re
import sys

import numpy as np
from PIL import Image

from polarbump_gl.check.green import slopes
from polarbump_gl.check.smoothing import pearson
from polarbump_gl.lab.height_audit import audit_main

# |r| from which a term follows the occlusion: texture sets' AO maps read a control of -0.26 to -0.98,
# Poly Haven models' ARM maps mostly -0.2 to +0.1 (their occlusion holds little of the map's detail).
MIN_R = 0.2
SCALES = (1.0, 2.0, 4.0, 8.0)  # texels: each term band-passed between this and 4 times it
_AO = re.compile(r"(_ao[_.]|ambientocclusion)", re.I)
_ARM = re.compile(r"_arm[_.]", re.I)


def against_occlusion(vectors: np.ndarray, occlusion: np.ndarray) -> tuple[float, float, float]:
    """(scale, r of the occlusion with dp/du, r with dq/dv as OpenGL reads it) for stored vectors
    (H, W, 3) = 2t - 1 and an occlusion (H, W), rows running down (v up = -row), at the scale of
    SCALES where the first r is most negative. Each field is band-passed as a Gaussian blur at the
    scale minus one at 4 times it (periodic: tiling sets)."""
    p, q, valid = slopes(vectors)
    p, q = np.where(valid, p, 0.0), np.where(valid, q, 0.0)
    dp_du = (np.roll(p, -1, 1) - np.roll(p, 1, 1)) / 2
    dq_dv = -(np.roll(q, -1, 0) - np.roll(q, 1, 0)) / 2
    h, w = occlusion.shape
    f2 = np.fft.fftfreq(h)[:, None] ** 2 + np.fft.rfftfreq(w)[None, :] ** 2
    spectra = [np.fft.rfft2(a) for a in (occlusion, dp_du, dq_dv)]  # once, for every scale
    nan = float("nan")  # a constant occlusion says nothing
    best = (SCALES[0], nan, nan)
    for s in SCALES:
        g = np.exp(-2.0 * (np.pi * s) ** 2 * f2) - np.exp(-2.0 * (np.pi * 4.0 * s) ** 2 * f2)
        a, x, y = (np.fft.irfft2(f * g, s=(h, w))[valid] for f in spectra)
        r_x, r_y = pearson(a, x, nan), pearson(a, y, nan)
        if np.isfinite(r_x) and (not np.isfinite(best[1]) or r_x < best[1]):
            best = (s, r_x, r_y)
    return best


def verdict(r_x: float, r_y: float, truth: str) -> str:
    if not (np.isfinite(r_x) and np.isfinite(r_y)) or r_x > -MIN_R or abs(r_y) < MIN_R:
        return "silent"
    return "agrees" if ("opengl" if r_y < 0 else "directx") == truth else "contradicts"


def _occlusion(raw: bytes, packed: bool, shape: tuple[int, int]) -> np.ndarray:
    """The occlusion of an AO map (its grey) or of an ARM map (its red), at the normal map's size."""
    im = Image.open(io.BytesIO(raw)).convert("RGB")
    im = im.getchannel("R") if packed else im.convert("L")
    if im.size != shape[::-1]:
        im = im.resize(shape[::-1], Image.BILINEAR)
    return np.asarray(im, dtype=np.float64) / 255.0


def _read(row: dict, vectors: np.ndarray, path: str, raw: bytes, tag: str) -> tuple[str, str]:
    scale, r_x, r_y = against_occlusion(vectors, _occlusion(raw, tag == "ARM", vectors.shape[:2]))
    return f"{tag} {verdict(r_x, r_y, row['truth'])}", f"scale {scale:g}\tr_x {r_x:+.2f}\tr_y {r_y:+.2f}"


def main(argv: list[str]) -> int:
    # an AO map where the set has one, else the red of its ARM map
    kinds = [(_AO, "AO"), (_ARM, "ARM")]
    return audit_main(argv, "python -m polarbump_gl.lab.occlusion_audit", __doc__, kinds, _read)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
