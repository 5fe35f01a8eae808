"""One picture per finding (--images): the map beside its curl heatmap, the bad texels, or the
UV layout with the seams or tangents marked, coloured by the figure the finding rests on."""

from __future__ import annotations

import numpy as np

from polarbump_gl.check.green import curl_maps
from polarbump_gl.formats.output.heatmap import heatmap

SIDE = 512  # longest side of a picture's body


def _fit(a: np.ndarray) -> np.ndarray:
    k = max(1, int(np.ceil(max(a.shape[:2]) / SIDE)))
    return a[::k, ::k]


def map_rgb(t: np.ndarray) -> np.ndarray:
    rgb = t[..., :3] if t.shape[2] >= 3 else np.repeat(t[..., :1], 3, axis=2)
    return (np.clip(_fit(rgb), 0, 1) * 255).astype(np.uint8)


def _beside(*parts: np.ndarray) -> np.ndarray:
    h = max(p.shape[0] for p in parts)
    padded = [np.pad(p, ((0, h - p.shape[0]), (0, 6), (0, 0)), constant_values=255) for p in parts]
    return np.concatenate(padded, axis=1).astype(np.uint8)


def curl_picture(t: np.ndarray, wrong: str) -> np.ndarray:
    """The map, then |curl| read the other way than `wrong` (small: the convention that fits),
    then |curl| read as `wrong`, on one colour scale."""
    gl, dx, ok = curl_maps(2.0 * t[..., :3] - 1.0)
    fit, bad = (dx, gl) if wrong == "opengl" else (gl, dx)
    vmax = float(np.percentile(bad[ok], 99)) if ok.any() else 1.0
    other = "directx" if wrong == "opengl" else "opengl"
    return _beside(
        map_rgb(t),
        heatmap(_fit(fit), _fit(ok), vmax, f"|curl| as {other}", "slope/texel"),
        heatmap(_fit(bad), _fit(ok), vmax, f"|curl| as {wrong}", "slope/texel"),
    )


def texel_picture(t: np.ndarray, title: str) -> np.ndarray:
    """The map beside |length - 1| of its texels (and, for a two-channel map, its x and y)."""
    body = _fit(t)
    if t.shape[2] >= 3:
        off = np.abs(np.linalg.norm(2.0 * body[..., :3] - 1.0, axis=-1) - 1.0)
        label = "| |2t-1| - 1 |"
    else:
        off = np.abs(2.0 * body[..., 0] - 1.0)
        label = "|x|"
    short = title if len(title) <= 60 else title[:57] + "..."
    return _beside(map_rgb(t), heatmap(off, np.ones(off.shape, bool), max(float(off.max()), 0.1), short, label))


def _uv_field(shape: tuple[int, int], uv: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(field, mask) of a picture `shape`: 3x3-texel dots at uv (N, 2) holding values, the largest on top."""
    h, w = shape
    field = np.zeros((h, w))
    mask = np.zeros((h, w), bool)
    i = np.clip(((uv[:, 0] % 1.0) * w).astype(int), 0, w - 1)
    j = np.clip(((1.0 - uv[:, 1] % 1.0) * h).astype(int), 0, h - 1)
    order = np.argsort(values)  # the largest drawn last
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            jj, ii = np.clip(j[order] + dj, 0, h - 1), np.clip(i[order] + di, 0, w - 1)
            field[jj, ii] = values[order]
            mask[jj, ii] = True
    return field, mask


def uv_points_picture(t: np.ndarray, uv: np.ndarray, values: np.ndarray, vmax: float, title: str, unit: str):
    """Points at uv (N, 2) coloured by values over the dimmed map (the UV layout as the map holds it)."""
    base = map_rgb(t)
    field, mask = _uv_field(base.shape[:2], uv, values)
    return _beside(base, heatmap(field, mask, vmax, title, unit))


def smoothing_picture(t: np.ndarray, uv: np.ndarray, predicted: np.ndarray, read: np.ndarray) -> np.ndarray:
    """The map; the green channel the mesh's smoothing predicts (Nf.B) at points over its faces; the
    green the map holds there, read as OpenGL: one scale, mid-bar = 0. Alike where the map is OpenGL,
    one the negative of the other where it is DirectX."""
    base = map_rgb(t)
    scale = 2.0 * float(np.percentile(np.abs(predicted), 99)) or 1.0
    keep = slice(None, None, max(1, len(uv) // 40_000))  # enough dots to see the layout, drawn quickly
    parts = [base]
    for values, title in ((predicted, "y the smoothing predicts"), (read - read.mean(), "y in the map, as OpenGL")):
        field, mask = _uv_field(base.shape[:2], uv[keep], np.clip(values[keep] / scale + 0.5, 0.0, 1.0))
        parts.append(heatmap(field, mask, 1.0, title, "0.5 = 0"))
    return _beside(*parts)
