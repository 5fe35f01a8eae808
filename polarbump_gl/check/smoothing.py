"""Green channel, the second witness: the low-poly's smoothing baked into the map.

A baker stores the high-poly's normal in the low-poly's interpolated frame (T, B, N). Where the
low-poly is smooth-shaded across turns that the high-poly's flat faces do not share, the map
holds each face's own normal Nf in that frame: x = Nf.T and y = Nf.B (B = w cross(N, T)), a
pattern the mesh alone sets. The map's red channel follows x; its green follows y read in the
convention it was baked in, and -y read in the other. So the sign of the green channel's
correlation with y tells the convention, provided the red channel's correlation with x shows
the pattern is there at all. It needs no detail, only smoothing, and no UV island of its own:
it reads what the curl (green.py) reads least, a map of hard surfaces baked on a smooth cage.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from polarbump_gl.check.islands import face_uv_areas
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.mikktspace import CornerTangents
from polarbump_gl.vectors import unit_rows

# The red channel must follow the smoothing this much (Pearson r) for the green's sign to count, and
# the green as much either way. Maps that hold none of their mesh's smoothing (flat test planes, a dartboard,
# old_bed_frame) read |r| <= 0.04 on docs/check.md's corpus; Poly Haven models that hold it read
# r = 0.1 to 0.7 in red.
MIN_R = 0.1
# Below this RMS of the predicted (x, y) the mesh is too flat for its smoothing to show (a plane: 0).
MIN_PREDICTED = 0.01
SAMPLES = 200_000  # points over the faces, by UV area: r's sampling error ~ 1/sqrt(SAMPLES), far below MIN_R
ISLAND_SAMPLES = 20_000  # over one UV island: 1/sqrt(20000) = 0.007, still far below MIN_R
MIN_FACES = 16  # fewer faces than this hold too few independent turns to say
MIN_SAMPLES = 1000  # points with a finite frame and texel needed to read r at all


@dataclass
class Smoothing:
    verdict: str  # "opengl", "directx" or "undecided"
    r_red: float  # the red channel's correlation with x = Nf.T
    r_green: float  # the green channel's correlation with y = Nf.B, read as OpenGL
    predicted_rms: float  # RMS of the predicted (x, y): how much smoothing the mesh has
    samples: int
    why: str  # for "undecided": what is missing

    def as_dict(self) -> dict:
        return {
            "smoothing_verdict": self.verdict,
            "smoothing_r_red": round(self.r_red, 4),
            "smoothing_r_green": round(self.r_green, 4),
            "smoothing_predicted_rms": round(self.predicted_rms, 4),
        }


def pearson(a: np.ndarray, b: np.ndarray, constant: float = 0.0) -> float:
    """Pearson's r of two samples; `constant` where either is constant."""
    a, b = a - a.mean(), b - b.mean()
    d = float(np.sqrt((a * a).sum() * (b * b).sum()))
    return float((a * b).sum() / d) if d > 0 else constant


def predicted_and_read(vectors: np.ndarray, mesh: Mesh, ct: CornerTangents, samples: int = SAMPLES, faces=None):
    """(predicted x, predicted y, the map's x, the map's y read as OpenGL, the points' UVs) at
    `samples` points spread over the faces by UV area (a fixed seed: the same points every run), the
    map read at the nearest texel (UVs modulo 1); None where no face has a UV area and a MikkTSpace
    frame. faces: only these faces' points (a UV island)."""
    # an island's faces alone (in mesh order: the same points as a whole-mesh draw weighted to them),
    # so that its per-face work does not cover the whole mesh (0.86 s an island on 2M faces)
    faces = np.arange(len(mesh.indices)) if faces is None else np.sort(np.asarray(faces, dtype=np.int64))
    idx = mesh.indices[faces]
    uv3 = mesh.uvs[idx].astype(np.float64)  # (F, 3, 2)
    area = face_uv_areas(mesh, faces)
    p3 = mesh.positions[idx].astype(np.float64)
    nf, ok = unit_rows(np.cross(p3[:, 1] - p3[:, 0], p3[:, 2] - p3[:, 0]))
    weight = np.where(ok & ct.defined[faces].all(axis=1), area, 0.0)
    if not weight.sum() > 0:
        return None
    rng = np.random.default_rng(0)
    f = rng.choice(len(idx), samples, p=weight / weight.sum())
    s, t = np.sqrt(rng.random(samples)), rng.random(samples)
    bc = np.stack([1.0 - s, s * (1.0 - t), s * t], axis=1)[:, :, None]  # uniform over each triangle
    n = unit_rows((unit_rows(mesh.normals[idx[f]].astype(np.float64))[0] * bc).sum(axis=1))[0]
    tg = (ct.tangent[faces[f]] * bc).sum(axis=1)
    tg = unit_rows(tg - n * (tg * n).sum(axis=1, keepdims=True))[0]
    b = np.where((ct.w[faces[f]] * bc[..., 0]).sum(axis=1) < 0, -1.0, 1.0)[:, None] * np.cross(n, tg)
    face_n = nf[f] * np.where((nf[f] * n).sum(axis=1) < 0, -1.0, 1.0)[:, None]  # the side the normals face
    uv = (uv3[f] * bc).sum(axis=1)
    uv -= np.floor(uv)
    h, w = vectors.shape[:2]
    i = np.clip((uv[:, 0] * w).astype(np.int64), 0, w - 1)
    j = np.clip(((1.0 - uv[:, 1]) * h).astype(np.int64), 0, h - 1)
    return (face_n * tg).sum(axis=1), (face_n * b).sum(axis=1), vectors[j, i, 0], vectors[j, i, 1], uv


def smoothing_witness(
    vectors: np.ndarray, mesh: Mesh, ct: CornerTangents, faces=None, samples: int = SAMPLES
) -> Smoothing:
    """The green channel's convention as the mesh's smoothing baked into the map tells it, from
    stored vectors (H, W, 3) = 2t - 1 and the mesh's MikkTSpace corners (faces: over these only)."""
    n = len(mesh.indices) if faces is None else len(faces)
    if n < MIN_FACES:
        return Smoothing("undecided", 0.0, 0.0, 0.0, 0, f"only {n} faces")
    got = predicted_and_read(vectors, mesh, ct, samples, faces)
    if got is None:
        return Smoothing("undecided", 0.0, 0.0, 0.0, 0, "no face has both a UV area and a tangent frame")
    px, py, mx, my, _ = got
    finite = np.isfinite(px) & np.isfinite(py) & np.isfinite(mx) & np.isfinite(my)  # positions near float32's limit
    if finite.sum() < MIN_SAMPLES:
        return Smoothing("undecided", 0.0, 0.0, 0.0, int(finite.sum()), "too few points with a finite frame")
    px, py, mx, my = px[finite], py[finite], mx[finite], my[finite]
    rms = float(np.sqrt((px * px + py * py).mean()))
    r_red, r_green = pearson(mx, px), pearson(my, py)
    out = Smoothing("undecided", r_red, r_green, rms, len(px), "")
    if rms < MIN_PREDICTED:
        out.why = f"the mesh is too flat for its smoothing to show (predicted RMS {rms:.3f})"
    elif r_red < MIN_R:
        out.why = f"the map does not hold the mesh's smoothing (red channel r = {r_red:+.2f})"
    elif abs(r_green) < MIN_R:
        out.why = f"the green channel does not follow the smoothing (r = {r_green:+.2f})"
    else:
        out.verdict = "opengl" if r_green > 0 else "directx"
    return out
