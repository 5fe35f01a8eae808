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

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.formats.png16 import write_png16
from polarbump_gl.formats.textures import load_image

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
    c = texels.shape[2]
    arr = texels[..., :3].mean(axis=2) if c >= 3 else texels[..., 0]  # LA: grey plus alpha
    if not np.isfinite(arr).all():
        raise InputError(source, "height map contains NaN or Inf")
    return np.clip(arr, 0.0, 1.0)


def height_to_normal(height: np.ndarray, strength: float = 1.0, y_up: bool = True) -> np.ndarray:
    """Unit tangent-space normals (H, W, 3) from a height map (H, W).

    ``strength`` is in height units per texel: a height step of 1/strength
    across one texel gives a 45 degree slope.  Central differences wrap
    around the borders because normal maps tile.
    """
    h = np.asarray(height, dtype=np.float64)
    if h.ndim != 2 or h.size == 0:
        raise InputError("height map", f"expected a 2-D array, got shape {h.shape}")
    if not np.isfinite(h).all():
        raise InputError("height map", "contains NaN or Inf")
    if not np.isfinite(strength):
        raise InputError("strength", f"must be a finite number, got {strength}")
    dx = (np.roll(h, -1, axis=1) - np.roll(h, 1, axis=1)) / 2.0
    dy = (np.roll(h, 1, axis=0) - np.roll(h, -1, axis=0)) / 2.0  # towards row 0 (image top)
    n = np.stack([-strength * dx, -strength * dy, np.ones_like(h)], axis=-1)
    n /= np.abs(n).max(axis=-1, keepdims=True)  # first to 1 at most: a huge strength cannot overflow the norm
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    if not y_up:
        n[..., 1] *= -1.0
    return n


def _quantize(n: np.ndarray, bits: int) -> np.ndarray:
    n = np.asarray(n, dtype=np.float64)
    if n.ndim != 3 or n.shape[2] != 3:
        raise InputError("normal map", f"expected shape (H, W, 3), got {n.shape}")
    if bits not in (8, 16):
        raise InputError("bits", f"must be 8 or 16, got {bits}")
    top = (1 << bits) - 1
    t = np.clip((n + 1.0) / 2.0, 0.0, 1.0)
    return np.rint(t * top).astype(np.uint8 if bits == 8 else np.uint16)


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
