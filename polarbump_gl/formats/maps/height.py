"""Height maps to tangent-space normal maps, and 8/16-bit normal-map PNG output.

Layout: arrays are in image layout (row 0 = top).  Normals use x = +u (left to
right) and y = +v (towards the image top) in the OpenGL/glTF "green up"
convention; ``y_up=False`` gives DirectX "green down".

Pillow cannot hold 16-bit-per-channel RGB, so 16-bit PNGs go through png16.py
(reading happens in textures.load_image).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl import budget
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.formats.maps.decode import load_image
from polarbump_gl.formats.maps.png16 import write_png16

# --bump-strength default, in height_to_normal's units: a full-range step (0 -> 1) between
# neighbouring texels is DEFAULT_STRENGTH texels tall. MTL `-bm m` multiplies it.
DEFAULT_STRENGTH = 10.0


def load_height(path, check=None) -> np.ndarray:
    """Read an image as linear height data in [0, 1], shape (H, W).

    Grey (L, I;16, 16-bit grey PNG) is used as is; colour is averaged over R, G, B;
    alpha is ignored; a palette image is expanded first (textures.load_image). `check(texels,
    path, "height")`, when given, sees the image first (materials.warn_if_doubtful).
    """
    if not Path(path).exists():
        raise InputError(path, "height map file not found")
    texels = load_image(path)  # 8 or 16 bits, no sRGB decode
    if check is not None:
        check(texels, path, "height")
    return height_from_texels(texels, path)


def height_from_texels(texels: np.ndarray, source) -> np.ndarray:
    """(H, W, C) linear image data (textures.load_image) -> (H, W) heights in [0, 1]."""
    h, w, c = texels.shape
    budget.check(f"the heights of a {w}x{h} map", h * w * HEIGHT_BYTES_PER_TEXEL, source)
    arr = texels[..., :3].mean(axis=2) if c >= 3 else texels[..., 0]  # LA: grey plus alpha
    if not np.isfinite(arr).all():
        raise InputError(source, "height map contains NaN or Inf")
    return np.clip(arr, 0.0, 1.0, out=arr) if c >= 3 else np.clip(arr, 0.0, 1.0)  # mean is a new array


HEIGHT_BYTES_PER_TEXEL = 10  # float64 heights and isfinite's bool mask (measured 9.001)
NORMAL_BYTES_PER_TEXEL = 13  # the float32 (H, W, 3) result, and isfinite's bool mask
_BAND_TEXELS = 1 << 18  # texels per band of height_to_normal: its float64 temporaries stay ~30 MB


def height_to_normal(height: np.ndarray, strength: float = 1.0, y_up: bool = True) -> np.ndarray:
    """Unit tangent-space normals (H, W, 3), float32, from a height map (H, W).

    ``strength`` is in height units per texel: a height step of 1/strength
    across one texel gives a 45 degree slope.  Central differences wrap
    around the borders because normal maps tile.  Computed in bands of rows, each in float64
    (the whole-image arithmetic, row for row), so only the float32 result is image-sized.
    """
    h = np.asarray(height)
    if h.ndim != 2 or h.size == 0:
        raise InputError("height map", f"expected a 2-D array, got shape {h.shape}")
    if not np.isfinite(strength):
        raise InputError("strength", f"must be a finite number, got {strength}")
    rows, cols = h.shape
    band = max(1, _BAND_TEXELS // cols)
    budget.check(
        f"height-to-normal of a {cols}x{rows} map",
        rows * cols * NORMAL_BYTES_PER_TEXEL + 100 * min(band, rows) * cols,
        "height map",
    )
    if not np.isfinite(h).all():
        raise InputError("height map", "contains NaN or Inf")
    out = np.empty((rows, cols, 3), np.float32)
    for top in range(0, rows, band):
        end = min(top + band, rows)
        out[top:end] = _normal_band(h[np.arange(top - 1, end + 1) % rows], strength, y_up)  # one row each side
    return out


def _normal_band(h: np.ndarray, strength: float, y_up: bool) -> np.ndarray:
    """Normals of rows 1 .. -2 of `h` (the rows above and below give the vertical difference)."""
    h = np.asarray(h, dtype=np.float64)
    mid = h[1:-1]
    dx = (np.roll(mid, -1, axis=1) - np.roll(mid, 1, axis=1)) / 2.0
    dy = (h[:-2] - h[2:]) / 2.0  # towards row 0 (image top)
    n = np.stack([-strength * dx, -strength * dy, np.ones_like(mid)], axis=-1)
    n /= np.abs(n).max(axis=-1, keepdims=True)  # first to 1 at most: a huge strength cannot overflow the norm
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    if not y_up:
        n[..., 1] *= -1.0
    return n


def _quantize(n: np.ndarray, bits: int) -> np.ndarray:
    """rint((n + 1) / 2 * (2^bits - 1)), in float64, band by band: no image-sized float64 temporary."""
    n = np.asarray(n)
    if n.ndim != 3 or n.shape[2] != 3:
        raise InputError("normal map", f"expected shape (H, W, 3), got {n.shape}")
    if bits not in (8, 16):
        raise InputError("bits", f"must be 8 or 16, got {bits}")
    top = (1 << bits) - 1
    out = np.empty(n.shape, np.uint8 if bits == 8 else np.uint16)
    band = max(1, _BAND_TEXELS // max(n.shape[1], 1))
    for r in range(0, n.shape[0], band):
        t = np.clip((np.asarray(n[r : r + band], dtype=np.float64) + 1.0) / 2.0, 0.0, 1.0)
        out[r : r + band] = np.rint(t * top)
    return out


def encode_normal_map(n: np.ndarray, bits: int = 8) -> Image.Image:
    """8-bit RGB image of t = (n + 1) / 2.  16 bits needs save_normal_map (Pillow limit)."""
    if bits != 8:
        raise InputError("bits", "Pillow cannot hold 16-bit RGB; use save_normal_map(n, path, 16)")
    return Image.fromarray(_quantize(n, 8), "RGB")


def save_normal_map(n: np.ndarray, path, bits: int = 8) -> None:
    """Write t = (n + 1) / 2 as an 8- or 16-bit RGB PNG (atomically, never over an input file)."""
    q = _quantize(n, bits)
    if bits == 8:
        write_atomic(path, lambda tmp: Image.fromarray(q, "RGB").save(tmp, format="PNG"))
    else:
        write_atomic(path, lambda tmp: write_png16(tmp, q))
