"""Frames to pictures: sRGB encoding, PNG writing, difference heatmaps with a legend."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from polarbump_gl import budget
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import save_npy, write_atomic
from polarbump_gl.formats.textures import srgb_to_linear
from polarbump_gl.progress import Stage

# The linear value at which each 8-bit sRGB level k = 1..255 starts: rint(srgb(c) * 255) is
# the number of edges <= c. A table over 2**16 equal cells of [0, 1] gives the level at each
# cell's start; the narrowest gap between edges (1 / (255 * 12.92) = 3e-4, near black) is wider
# than a cell (1.5e-5), so at most one edge lies inside a cell and one comparison finishes the
# count: the same levels as a binary search over the edges, in two table look-ups.
_SRGB8_EDGES = srgb_to_linear((np.arange(1, 256) - 0.5) / 255.0)
_CELLS = 1 << 16
_CELL_LEVEL = np.searchsorted(_SRGB8_EDGES, np.arange(_CELLS) / _CELLS, side="right").astype(np.uint8)
_NEXT_EDGE = np.append(_SRGB8_EDGES, np.inf)  # _NEXT_EDGE[k]: where level k + 1 starts
# the same edges for float32 input: the smallest float32 >= each edge, so c >= it iff c >= the edge
_NEXT_EDGE32 = _NEXT_EDGE.astype(np.float32)
_NEXT_EDGE32 = np.where(_NEXT_EDGE32 < _NEXT_EDGE, np.nextafter(_NEXT_EDGE32, np.float32(np.inf)), _NEXT_EDGE32)


def to_srgb8(color: np.ndarray, mask: np.ndarray, background=(0.12, 0.12, 0.14)) -> np.ndarray:
    """(H, W, 3) linear float -> uint8 sRGB; uncovered pixels get `background` (sRGB, 0..1).
    NaN counts as 0 and +-Inf as 1 or 0, as np.nan_to_num then the clip would give. float32
    frames are worked in float32 (every step is exact there: the clip, the power-of-two scale
    to a cell and the comparison with float32 edges), float64 in float64."""
    out = encode_srgb8(color)
    out[~mask] = np.clip(np.rint(np.asarray(background, dtype=np.float64) * 255.0), 0, 255)
    return out


def encode_srgb8(color: np.ndarray) -> np.ndarray:
    """Linear float -> uint8 sRGB levels, exactly rint(srgb(c) * 255) of the clipped value."""
    linear = np.asarray(color)
    if linear.dtype != np.float32:
        linear = linear.astype(np.float64, copy=False)
    c = np.fmax(linear, 0.0, dtype=linear.dtype)  # fmax ignores NaN: NaN -> 0
    np.fmin(c, 1.0, out=c)
    cell = (c * _CELLS).astype(np.int32)
    np.minimum(cell, _CELLS - 1, out=cell)
    level = _CELL_LEVEL[cell]
    edges = _NEXT_EDGE32 if c.dtype == np.float32 else _NEXT_EDGE
    out = level + (c >= edges[level])
    return out.astype(np.uint8, copy=False)


# zlib level of the frames written: measured on the default run's three PNGs and a textured
# 800x600 frame (docs/jobs.md), level 2 writes within 1 % of Pillow's default 6 on rendered
# frames (11 % more on a busy texture) in 0.55x its time; 9 saves 4 % in 5x the time.
PNG_LEVEL = 2


def save_png(path, pixels: np.ndarray) -> Path:
    """Write an 8-bit PNG atomically (files.write_atomic: never over an input file)."""
    try:
        return write_atomic(path, lambda tmp: Image.fromarray(pixels).save(tmp, format="PNG", compress_level=PNG_LEVEL))
    except MemoryError:  # on PngQueue's thread too, where no Stage is open
        raise budget.out_of_memory(f"writing {Path(path).name}") from None


def save_frame(
    frame, png, npy=None, background=(0.12, 0.12, 0.14), write_png: Callable[[Path, np.ndarray], object] = save_png
) -> np.ndarray:
    """A rendered Frame as its 8-bit sRGB PNG and, when `npy` is given, its linear float32
    frame with NaN background: what render.py, turntables and batches write per frame.
    Returns the PNG's pixels, for a caller that compares frames in 8-bit sRGB. `write_png`
    (path, pixels) writes the PNG: save_png by default, png_queue.PngQueue.put in the background.

    A frame whose covered pixels are not all finite is refused, not written: NaN or Inf there
    means a value (an option, a material's Kd/Ks/baseColorFactor) overflowed float32."""
    h, w = frame.mask.shape
    with Stage(f"encoding and writing a {w}x{h} frame", show=False):  # names the stage of a MemoryError
        check_finite(frame, png)
        pixels = to_srgb8(frame.color, frame.mask, background)
        write_png(png, pixels)
        if npy is not None:
            save_npy(npy, frame.with_background(np.nan))
    return pixels


def check_finite(frame, where) -> None:
    covered = np.asarray(frame.color)[np.asarray(frame.mask)]
    bad = int((~np.isfinite(covered)).any(axis=-1).sum())
    if bad:
        raise InputError(
            where,
            f"{bad} of {len(covered)} covered pixels came out NaN or Inf: a light or material value "
            "(--ks, --kd, --ambient, --light-intensity, Kd/Ks, baseColorFactor) overflows float32; nothing written",
        )


def _inferno_like(t: np.ndarray) -> np.ndarray:
    """A dark-to-bright map (black, purple, orange, yellow-white) without matplotlib."""
    stops = np.array([[0, 0, 4], [87, 16, 110], [188, 55, 84], [249, 142, 9], [252, 255, 164]], float)
    x = np.clip(t, 0.0, 1.0) * (len(stops) - 1)
    i = np.minimum(x.astype(int), len(stops) - 2)
    f = (x - i)[..., None]
    return stops[i] * (1 - f) + stops[i + 1] * f


def heatmap(diff: np.ndarray, mask: np.ndarray, vmax: float, title: str, unit: str = "8-bit levels") -> np.ndarray:
    """(H, W) non-negative error -> RGB picture with a colour bar labelled 0 .. vmax."""
    h, w = diff.shape
    vmax = float(vmax) if vmax > 0 else 1.0
    body = np.full((h, w, 3), 40.0)  # uncovered: dark grey; the colour map only where covered
    body[mask] = _inferno_like(np.nan_to_num(diff[mask]) / vmax)
    bar_w, pad = 70, 8
    canvas = np.full((max(h, 120), w + bar_w + pad, 3), 255.0)
    canvas[:h, :w] = body
    bar_h = max(h - 40, 40)
    ramp = _inferno_like(np.linspace(1.0, 0.0, bar_h))[:, None, :]
    canvas[20 : 20 + bar_h, w + pad : w + pad + 16] = ramp
    img = Image.fromarray(np.clip(canvas, 0, 255).astype(np.uint8))
    draw = ImageDraw.Draw(img)
    font = ImageFont.load_default()
    x = w + pad + 20
    draw.text((x, 16), f"{vmax:.3g}", fill=(0, 0, 0), font=font)
    draw.text((x, 12 + bar_h // 2), f"{vmax / 2:.3g}", fill=(0, 0, 0), font=font)
    draw.text((x, 12 + bar_h), "0", fill=(0, 0, 0), font=font)
    draw.text((w + pad, 2), unit[:12], fill=(0, 0, 0), font=font)
    draw.text((4, 4), title, fill=(255, 255, 255), font=font)
    return np.asarray(img)
