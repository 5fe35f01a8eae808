"""Frames to pictures: sRGB encoding, PNG writing, difference heatmaps with a legend."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import save_npy, write_atomic
from polarbump_gl.formats.textures import srgb_to_linear

# The linear value at which each 8-bit sRGB level k = 1..255 starts: rint(srgb(c) * 255) is
# the number of edges <= c (0 of 2e6 evenly spaced values differ from the float64 pow).
_SRGB8_EDGES = srgb_to_linear((np.arange(1, 256) - 0.5) / 255.0)


def _float32_level_table(shift: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """The level count as a table over float32 bit patterns: bucket b = bits >> shift holds the
    level of its lowest value and the bits of the one edge inside it (none is 0xFFFFFFFF). The
    edges are at least 0.89 % apart in value and a 7-mantissa-bit bucket spans 0.78 %, so no
    bucket holds two; the level of x is base[b] + (bits(x) >= edge[b]), exactly the count."""
    n = 1 << (32 - shift)
    low = (np.arange(n, dtype=np.uint64) << shift).astype(np.uint32)
    with np.errstate(invalid="ignore"):  # NaN patterns: never looked up, nan_to_num comes first
        base = np.searchsorted(_SRGB8_EDGES, low.view(np.float32).astype(np.float64), side="right")
    up = _SRGB8_EDGES.astype(np.float32)  # each edge rounded up to float32: e <= x iff bits(up) <= bits(x)
    up = np.where(up.astype(np.float64) < _SRGB8_EDGES, np.nextafter(up, np.float32(np.inf)), up).view(np.uint32)
    bucket = up >> shift
    if np.bincount(bucket, minlength=n).max() > 1:
        raise AssertionError("two sRGB level edges share a bucket: use a smaller shift")
    edge = np.full(n, 0xFFFFFFFF, np.uint32)
    edge[bucket] = up
    base[bucket[up == low[bucket]]] -= 1  # an edge at a bucket's first value is counted by the compare
    negative = low >= 0x80000000
    base[negative], edge[negative] = 0, 0xFFFFFFFF
    return base.astype(np.uint8), edge


_LEVEL_BASE, _LEVEL_EDGE = _float32_level_table()


def to_srgb8(color: np.ndarray, mask: np.ndarray, background=(0.12, 0.12, 0.14)) -> np.ndarray:
    """(H, W, 3) linear float -> uint8 sRGB; uncovered pixels get `background` (sRGB, 0..1).
    float32 frames go through the bit-pattern table (3-5x faster than a binary search at 1080p,
    the same levels); float64 ones through the edges themselves."""
    color = np.asarray(color)
    if color.dtype == np.float32:
        bits = np.nan_to_num(color).view(np.uint32)
        bucket = bits >> 16
        out = _LEVEL_BASE[bucket] + (bits >= _LEVEL_EDGE[bucket]).astype(np.uint8)
    else:
        linear = np.nan_to_num(color.astype(np.float64, copy=False))
        out = np.searchsorted(_SRGB8_EDGES, linear, side="right").astype(np.uint8)
    out[~mask] = np.clip(np.rint(np.asarray(background, dtype=np.float64) * 255.0), 0, 255)
    return out


def save_png(path, pixels: np.ndarray) -> Path:
    """Write an 8-bit PNG atomically (files.write_atomic: never over an input file)."""
    return write_atomic(path, lambda tmp: Image.fromarray(pixels).save(tmp, format="PNG"))


def save_frame(frame, png, npy=None, background=(0.12, 0.12, 0.14)) -> None:
    """A rendered Frame as its 8-bit sRGB PNG and, when `npy` is given, its linear float32
    frame with NaN background: what render.py, turntables and batches write per frame.

    A frame whose covered pixels are not all finite is refused, not written: NaN or Inf there
    means a value (an option, a material's Kd/Ks/baseColorFactor) overflowed float32."""
    check_finite(frame, png)
    save_png(png, to_srgb8(frame.color, frame.mask, background))
    if npy is not None:
        save_npy(npy, frame.with_background(np.nan))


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
    body = _inferno_like(np.nan_to_num(diff) / vmax)
    body[~mask] = (40, 40, 40)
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
