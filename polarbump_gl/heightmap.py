"""Height maps to tangent-space normal maps, and 8/16-bit normal-map PNG output.

Layout: arrays are in image layout (row 0 = top).  Normals use x = +u (left to
right) and y = +v (towards the image top) in the OpenGL/glTF "green up"
convention; ``y_up=False`` gives DirectX "green down".

Pillow cannot hold 16-bit-per-channel RGB: it opens a 16-bit RGB(A) PNG as mode
"RGB"/"RGBA" keeping only the high byte of each sample.  So 16-bit PNGs are
written and read here with zlib + struct (``save_normal_map``/``read_png16``).
"""
from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
from PIL import Image

from .errors import InputError

_PNG_SIG = b"\x89PNG\r\n\x1a\n"
_PNG_CHANNELS = {0: 1, 2: 3, 4: 2, 6: 4}  # colour type -> samples per pixel


def load_height(path) -> np.ndarray:
    """Read an image as linear height data in [0, 1], shape (H, W)."""
    try:
        with Image.open(path) as im:
            if _is_png16_colour(im):
                arr = read_png16(path).astype(np.float64) / 65535.0
            else:
                im.load()
                arr = _pil_to_unit(im)
    except FileNotFoundError:
        raise InputError(path, "height map file not found") from None
    except InputError:
        raise
    except Exception as err:  # Pillow raises many unrelated types on corrupt data
        raise InputError(path, f"cannot decode height map ({err})") from None
    if arr.ndim == 3:
        arr = arr[..., :3].mean(axis=2) if arr.shape[2] >= 3 else arr[..., 0]  # drop alpha
    if not np.isfinite(arr).all():
        raise InputError(path, "height map contains NaN or Inf")
    return np.clip(arr, 0.0, 1.0)


def _is_png16_colour(im: Image.Image) -> bool:
    # Before load(), the PNG tile's raw mode tells the sample depth; Pillow would
    # keep only the high byte of 16-bit colour samples, so we decode those ourselves.
    return im.format == "PNG" and bool(im.tile) and str(im.tile[0][3]).endswith(";16B") \
        and im.mode in ("RGB", "RGBA")


def _pil_to_unit(im: Image.Image) -> np.ndarray:
    mode = im.mode
    if mode.startswith("I;16"):
        return np.asarray(im).astype(np.float64) / 65535.0
    if mode == "I":
        a = np.asarray(im).astype(np.float64)
        return a / (65535.0 if a.max() > 255 else 255.0)  # 16-bit data often lands in "I"
    if mode == "F":
        return np.asarray(im).astype(np.float64)
    if mode in ("1", "P", "PA", "CMYK", "YCbCr", "LAB", "HSV"):
        im = im.convert("RGBA" if "A" in mode else "RGB")
    return np.asarray(im).astype(np.float64) / 255.0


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
    """Write t = (n + 1) / 2 as an 8- or 16-bit RGB PNG."""
    q = _quantize(n, bits)
    if bits == 8:
        Image.fromarray(q, "RGB").save(path, format="PNG")
    else:
        write_png16(q, path)


def write_png16(samples: np.ndarray, path) -> None:
    """Write (H, W, 3) uint16 as a 16-bit RGB PNG (filter 0 on every row)."""
    a = np.ascontiguousarray(samples, dtype=">u2")
    h, w, c = a.shape
    if c != 3:
        raise InputError("normal map", f"expected 3 channels, got {c}")
    rows = np.concatenate([np.zeros((h, 1), np.uint8), a.view(np.uint8).reshape(h, w * 6)], axis=1)

    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    png = _PNG_SIG + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 2, 0, 0, 0)) \
        + chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + chunk(b"IEND", b"")
    Path(path).write_bytes(png)


def read_png16(path) -> np.ndarray:
    """Read a non-interlaced 16-bit PNG as (H, W, C) uint16, C = 1..4."""
    try:
        data = Path(path).read_bytes()
    except OSError as err:
        raise InputError(path, f"cannot read file ({err.strerror or err})") from None
    if data[:8] != _PNG_SIG:
        raise InputError(path, "not a PNG file (bad signature)")
    pos, idat, ihdr = 8, [], None
    while pos + 8 <= len(data):
        length, kind = struct.unpack_from(">I4s", data, pos)
        body = data[pos + 8: pos + 8 + length]
        if len(body) < length:
            raise InputError(path, f"truncated PNG chunk {kind!r}")
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    if ihdr is None:
        raise InputError(path, "PNG has no IHDR chunk")
    w, h, depth, ctype, _, _, interlace = ihdr
    if depth != 16 or ctype not in _PNG_CHANNELS or interlace:
        raise InputError(path, f"not a non-interlaced 16-bit PNG (depth {depth}, colour type {ctype})")
    ch = _PNG_CHANNELS[ctype]
    bpp, stride = 2 * ch, 2 * ch * w
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error as err:
        raise InputError(path, f"corrupt PNG image data ({err})") from None
    if len(raw) < h * (stride + 1):
        raise InputError(path, "truncated PNG image data")
    rows = np.frombuffer(raw, np.uint8, h * (stride + 1)).reshape(h, stride + 1)
    out = np.zeros((h, stride), np.uint8)
    prev = np.zeros(stride, np.uint8)
    for r in range(h):
        out[r] = prev = _unfilter(rows[r, 0], rows[r, 1:], prev, bpp, path)
    return out.view(">u2").reshape(h, w, ch).astype(np.uint16)


def _unfilter(ftype: int, line: np.ndarray, prev: np.ndarray, bpp: int, path) -> np.ndarray:
    if ftype == 0:
        return line.copy()
    if ftype == 2:
        return line + prev  # uint8 arithmetic wraps mod 256, as PNG requires
    if ftype == 1:
        # Sub: running sum per byte lane; uint8 cumsum wraps mod 256.
        return np.cumsum(line.reshape(-1, bpp), axis=0, dtype=np.uint8).reshape(-1)
    if ftype not in (3, 4):
        raise InputError(path, f"bad PNG filter type {ftype}")
    # Average/Paeth depend on the byte just decoded: sequential, so plain Python.
    cur, up = bytearray(line.tobytes()), prev.tobytes()
    for i in range(len(cur)):
        a = cur[i - bpp] if i >= bpp else 0
        b = up[i]
        if ftype == 3:
            cur[i] = (cur[i] + ((a + b) >> 1)) & 0xFF
        else:
            c = up[i - bpp] if i >= bpp else 0
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[i] = (cur[i] + pred) & 0xFF
    return np.frombuffer(bytes(cur), np.uint8)
