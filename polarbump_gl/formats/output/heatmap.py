"""Difference heatmaps: a per-pixel error as a picture with a labelled colour bar (compare, render.py's
polar-vs-tbn diff, the preview's overlay)."""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw, ImageFont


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
