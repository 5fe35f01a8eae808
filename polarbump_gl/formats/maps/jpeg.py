"""JPEG decoded straight into a NumPy array by simplejpeg (libjpeg-turbo), when it is installed
(the `fastjpeg` extra). Pillow decodes with the same library, but its pixels reach NumPy through
tobytes(), a packing pass as long as the decode itself: a 4096^2 RGB JPEG took 0.63 s through
Pillow and np.asarray, 0.16 s here, the same pixels (measured; tests/test_textures_gpu.py checks
they are equal). A file simplejpeg does not take (CMYK, progressive quirks, a corrupt one) is
left to Pillow, which words the error.
"""

from __future__ import annotations

import numpy as np
from PIL import Image


class DecodedImage:
    """Decoded pixels where a caller takes a PIL image: mode, size, info, np.asarray(...) and
    convert(...) behave as on one."""

    def __init__(self, pixels: np.ndarray, mode: str):
        self.pixels, self.mode = pixels, mode
        self.info: dict[str, object] = {}

    @property
    def size(self) -> tuple[int, int]:
        return self.pixels.shape[1], self.pixels.shape[0]

    def __array__(self, dtype=None, copy=None):
        return self.pixels if dtype is None else self.pixels.astype(dtype)

    def convert(self, mode: str) -> Image.Image:
        return Image.fromarray(self.pixels).convert(mode)

    def load(self) -> None:
        return None


def decode_jpeg(raw: bytes, check_size) -> DecodedImage | None:
    """A JPEG's pixels, its size checked by check_size(w, h) before they are decoded; None when
    it is not a JPEG, simplejpeg is not installed or does not take the file."""
    if raw[:3] != b"\xff\xd8\xff":
        return None
    try:
        import simplejpeg
    except ImportError:
        return None
    try:
        h, w, colorspace, _ = simplejpeg.decode_jpeg_header(raw)
    except ValueError:
        return None
    if colorspace not in ("Gray", "YCbCr", "RGB"):
        return None  # CMYK, YCCK: Pillow's conversion
    check_size(w, h)
    grey = colorspace == "Gray"
    try:
        px = simplejpeg.decode_jpeg(raw, colorspace="GRAY" if grey else "RGB")
    except ValueError:
        return None
    return DecodedImage(px[:, :, 0] if grey else px, "L" if grey else "RGB")
