"""Images as linear data: loading (8 or 16 bits), normal-map decoding, base-colour maps through the
sRGB table (formats/srgb.py)."""

from __future__ import annotations

import io
import struct
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from PIL import Image, UnidentifiedImageError

from polarbump_gl import budget
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import read_input
from polarbump_gl.formats.maps.jpeg import decode_jpeg
from polarbump_gl.formats.maps.png16 import png_header, read_png16, read_png_fast
from polarbump_gl.formats.srgb import SRGB8_LINEAR
from polarbump_gl.parallel_rows import for_bands
from polarbump_gl.progress import Stage

# The largest image accepted, checked from the header before any pixel is decoded: 8192 x 8192
# (the GL_MAX_TEXTURE_SIZE of most GPUs; as float64 RGBA that is already 2 GiB in memory).
MAX_IMAGE_PIXELS = 8192 * 8192
MAX_IMAGE_SIDE = 16384

FLAT_NORMAL = np.array([0.0, 0.0, 1.0])
NOT_A_NORMAL = 0.5  # decoded length below which a texel holds no direction


def depalette(img: Image.Image, source) -> Image.Image:
    """A palette image as RGB (RGBA with a tRNS chunk); a broken palette or tRNS (more alphas
    than palette entries: Pillow's "palette index out of range") is one InputError."""
    if img.mode != "P":
        return img
    try:
        return img.convert("RGBA" if "transparency" in img.info else "RGB")
    except (ValueError, OSError) as err:
        raise InputError(source, f"cannot decode palette image ({err}; a broken PLTE or tRNS chunk)") from None


def image_to_array(img: Image.Image, source) -> np.ndarray:
    """(H, W, C) float64 in [0, 1], row 0 = top, values untouched (no sRGB decode)."""
    img = depalette(img, source)
    if img.mode in ("I;16", "I;16B", "I;16L", "I;16N"):
        return np.asarray(img, dtype=np.float64)[:, :, None] / 65535.0
    if img.mode in ("I", "F"):
        a = np.asarray(img, dtype=np.float64)
        scale = 65535.0 if img.mode == "I" and a.max() > 255 else (255.0 if img.mode == "I" else 1.0)
        return np.clip(a / scale, 0.0, 1.0)[:, :, None]
    if img.mode not in ("L", "LA", "RGB", "RGBA"):
        try:
            img = img.convert("RGB")
        except (ValueError, OSError) as err:
            raise InputError(source, f"unsupported image mode {img.mode} ({err})") from None
    a = np.asarray(img, dtype=np.float64) / 255.0
    return a[:, :, None] if a.ndim == 2 else a


_PNG_CHANNELS = {0: 1, 2: 3, 3: 4, 4: 2, 6: 4}  # by colour type; a palette counted as RGBA (at most)


def check_decode_memory(w: int, h: int, channels: int, sample_bytes: int, source) -> None:
    """The memory budget (budget.py) of decoding: the float64 result, 8 bytes a sample, plus the
    decoder's own copies of the samples (measured at most 2 of them: tests/test_memory_budget.py)."""
    bits = 8 * sample_bytes
    budget.check(
        f"decoding a {w}x{h} {bits}-bit {channels}-channel image", w * h * channels * (8 + 3 * sample_bytes), source
    )


def check_image_size(w: int, h: int, source) -> None:
    if w < 1 or h < 1:
        raise InputError(source, f"image is {w}x{h}: it holds no pixels")
    if w > MAX_IMAGE_SIDE or h > MAX_IMAGE_SIDE or w * h > MAX_IMAGE_PIXELS:
        raise InputError(
            source,
            f"image is {w}x{h}; the limit is {MAX_IMAGE_PIXELS} pixels (8192x8192), at most {MAX_IMAGE_SIDE} per side",
        )


_DECODE_ERRORS = (UnidentifiedImageError, OSError, ValueError, SyntaxError, zlib.error, struct.error, EOFError)


@contextmanager
def decoding(source) -> Iterator[None]:
    """The one decode-error path: whatever a decoder (Pillow, libspng, simplejpeg, ours) raises on
    a corrupt file becomes one InputError naming the file; our own InputErrors pass as they are."""
    try:
        yield
    except InputError:
        raise
    except _DECODE_ERRORS as err:
        raise InputError(source, f"cannot decode image ({type(err).__name__}: {err})") from None


def open_image(raw: bytes, source) -> Image.Image:
    """Decoded Pillow image of encoded bytes (PNG, JPEG, TIFF, ...), its size checked from the
    header against MAX_IMAGE_PIXELS before the pixels are decoded."""
    fast = decode_jpeg(raw, lambda w, h: check_image_size(w, h, source))
    if fast is not None:
        return fast  # type: ignore[return-value]  # DecodedImage has the Image API its callers use
    with decoding(source):
        try:
            img = Image.open(io.BytesIO(raw))
            check_image_size(*img.size, source)
            wide = {"I": 4, "F": 4}.get(img.mode, 2 if img.mode.startswith("I;16") else 1)
            check_decode_memory(*img.size, len(img.getbands()), wide, source)
            img.load()
            return img
        except Image.DecompressionBombError:  # Pillow's own limit, above ours: read the size to say it
            check_image_size(*_header_size(raw), source)
            raise
        except UnidentifiedImageError:
            raise InputError(source, "cannot decode image (not a format Pillow reads: PNG, JPEG, TIFF, ...)") from None


def _header_size(raw: bytes) -> tuple[int, int]:
    """The size an image header states, without Pillow's bomb check (nothing is decoded)."""
    limit, Image.MAX_IMAGE_PIXELS = Image.MAX_IMAGE_PIXELS, None
    try:
        with Image.open(io.BytesIO(raw)) as img:
            return img.size
    finally:
        Image.MAX_IMAGE_PIXELS = limit


def image_bytes_to_array(raw: bytes, source) -> np.ndarray:
    """Encoded image bytes as linear data, 8 or 16 bits per channel (16-bit PNG decoded here)."""
    with decoding(source):
        head = png_header(raw)  # any PNG: its size is checked before a decoder allocates
        if head is not None:
            check_image_size(head[0], head[1], source)
            check_decode_memory(head[0], head[1], _PNG_CHANNELS.get(head[3], 4), 2 if head[2] == 16 else 1, source)
            px = read_png_fast(raw)
            if px is None:
                px = read_png16(raw)  # None unless a 16-bit PNG, which Pillow would truncate
            if px is not None:
                return px / (65535.0 if px.dtype == np.uint16 else 255.0)
    return image_to_array(open_image(raw, source), source)


def load_image(path) -> np.ndarray:
    """Read an image file as linear data, 8 or 16 bits per channel."""
    with Stage(f"reading {Path(path).name}"):
        return image_bytes_to_array(read_input(path, "image file"), path)


def _texels8(img: Image.Image, source) -> np.ndarray | None:
    img = depalette(img, source)
    if img.mode not in ("L", "LA", "RGB", "RGBA"):
        return None
    a = np.asarray(img)
    return a[:, :, None] if a.ndim == 2 else a


def load_texels8(source, label) -> np.ndarray | None:
    """(H, W, C) uint8 stored texels of an 8-bit image (a path, or a PIL image from a glTF),
    undecoded; None for any other depth (16-bit, float), which load_image reads."""
    if not isinstance(source, (str, Path)):
        return _texels8(source, label)
    with Stage(f"reading {Path(source).name}"):
        raw = read_input(source, "image file")
        with decoding(source):
            head = png_header(raw)
            if head is not None:
                check_image_size(head[0], head[1], source)
                if head[2] != 8:
                    return None
                px = read_png_fast(raw)
                if px is not None:
                    return px
        return _texels8(open_image(raw, label), label)


def as_rgb(texels: np.ndarray) -> np.ndarray:
    """(H, W, 3) colour of any image: grey is repeated, alpha dropped (grey+alpha gives grey)."""
    c = texels.shape[2]
    if c >= 3:
        return texels[:, :, :3]
    return np.repeat(texels[:, :, :1], 3, axis=2)


def decode_normal_map(texels: np.ndarray, source, scale: float = 1.0, y_up: bool = True) -> np.ndarray:
    """The one normal-map decoder: stored texels, uint8 as the file holds them or float in [0, 1],
    to unit tangent-space normals, float32. uint8 texels give what their float value t / 255
    gives, bit for bit (decoded per distinct texel when big, _decode_distinct8)."""
    if texels.dtype == np.uint8:
        return _decode_distinct8(texels, source, scale, y_up)
    return _decode_in_bands(texels, source, scale, y_up)


def _decode_in_bands(texels: np.ndarray, source, scale: float = 1.0, y_up: bool = True) -> np.ndarray:
    """Stored texels t in [0,1] -> unit tangent-space normals n = normalize(2t - 1), float32.

    xy is scaled by `scale`; y is negated for DirectX-style (green down) maps. A texel that
    is no normal becomes the flat normal (0, 0, 1): one whose decoded length, before the
    scale, is below NOT_A_NORMAL. That includes the length-below-1e-6 rule, and also 8-bit
    mid-grey (128, 128, 128), which decodes to length 0.0068 (8 bits cannot hold 0.5) and
    would otherwise become a unit normal 54.7 degrees off +Z. A real texel has length 1 up
    to quantisation (within 0.01 for 8 bits).
    """
    c = texels.shape[2]
    if c < 3:
        raise InputError(
            source, f"a normal map needs RGB channels, this image has {c} (greyscale: pass it as a height map instead)"
        )
    out = np.empty(texels.shape[:2] + (3,), np.float32)
    rows = max(1, _DECODE_TEXELS // max(texels.shape[1], 1))
    with Stage(f"decoding normal map {Path(str(source)).name}"):  # a terminal line if over a second

        def work(start: int, stop: int) -> None:  # in bands: the float64 temporaries stay small
            out[start:stop] = _decode_band(texels[start:stop, :, :3], scale, y_up)

        for_bands(work, texels.shape[0], rows)  # on every core
    return out


_DECODE_TEXELS = 1 << 20  # texels per band of _decode_in_bands
DISTINCT_MIN_TEXELS = 1 << 20  # from this size an 8-bit map is decoded per distinct texel


def _decode_distinct8(texels: np.ndarray, source, scale: float = 1.0, y_up: bool = True) -> np.ndarray:
    """_decode_in_bands of uint8 texels (as texels / 255), bit for bit, computed once per
    distinct (r, g, b): a 4096^2 map holds far fewer distinct texels than texels, and the
    float64 decode of each is what costs (1.0 s of CPU for 4096^2 in bands, measured; this
    way a few hundred ms, most of it the gather of the result)."""
    c = texels.shape[2]
    h, w = texels.shape[:2]
    if c < 3 or h * w < DISTINCT_MIN_TEXELS:
        return _decode_in_bands(texels / 255.0, source, scale, y_up)  # the error, or a small map
    with Stage(f"decoding normal map {Path(str(source)).name}"):
        rgb = texels[:, :, :3]
        key = rgb[:, :, 0].astype(np.int32) << 16
        key |= rgb[:, :, 1].astype(np.int32) << 8
        key |= rgb[:, :, 2]
        seen = np.zeros(1 << 24, bool)
        seen[key] = True
        values = np.flatnonzero(seen)
        if len(values) > h * w // 4:  # hardly any texel repeats: no gain over the bands
            return _decode_in_bands(texels / 255.0, source, scale, y_up)
        index = np.empty(1 << 24, np.int32)
        index[values] = np.arange(len(values), dtype=np.int32)
        distinct = np.stack([values >> 16, (values >> 8) & 255, values & 255], axis=1)[:, None, :] / 255.0
        table = _decode_band(distinct, scale, y_up).astype(np.float32)[:, 0, :]  # the same per-texel steps
        out = np.empty((h, w, 3), np.float32)

        def work(start: int, stop: int) -> None:
            np.take(table, index[key[start:stop]], axis=0, out=out[start:stop])

        for_bands(work, h, max(1, _DECODE_TEXELS // w))
    return out


def _length(n: np.ndarray) -> np.ndarray:
    """|n| over the last axis of 3, as np.linalg.norm sums it ((x^2 + y^2) + z^2, the same
    bits) without its generic reduction, which is several times slower on images."""
    x, y, z = n[..., 0], n[..., 1], n[..., 2]
    return np.sqrt(x * x + y * y + z * z)[..., None]


def _decode_band(t: np.ndarray, scale: float, y_up: bool) -> np.ndarray:
    """In place where it can be: the same operations, in the same order, as the whole-image
    form (the same bits), with half the passes over memory."""
    n = np.asarray(t, dtype=np.float64) * 2.0 - 1.0
    length = _length(n)
    ok = length >= NOT_A_NORMAL
    if scale != 1.0:
        n[:, :, :2] *= scale
        length = _length(n)
    if not y_up:
        n[:, :, 1] *= -1.0  # (-y)^2 = y^2 exactly: the length stands
    ok &= length > 1e-6  # a scale of 0 on a texel with z = 0
    np.divide(n, np.where(ok, length, 1.0), out=n)
    n[~ok[:, :, 0]] = FLAT_NORMAL
    return n


def base_color_linear(material) -> np.ndarray | None:
    """A material's base-colour map as float64 linear RGB: an sRGB-encoded uint8 map decoded
    with the exact formula (the GPU's decode of the same texels is within SRGB_DECODE_TOLERANCE
    of it, tests/test_textures_gpu.py), a float map as it is."""
    m = material.base_color_map
    if m is None:
        return None
    return SRGB8_LINEAR[m] if m.dtype == np.uint8 else m.astype(np.float64)
