"""16-bit PNG read/write: Pillow truncates 16-bit RGB PNGs to 8 bits, so we decode them ourselves,
with libspng (pyspng, the `fastpng` extra) where it is installed and handles the file. On a 4096^2
16-bit RGB map it is 3.7x faster than the NumPy decoder below on rows filtered None/Sub/Up and
17x faster where rows use Paeth or Average (the NumPy decoder's anti-diagonal sweep); figures
in docs/scaling.md. OpenCV's imread is as fast but a far larger dependency."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

_SIG = b"\x89PNG\r\n\x1a\n"
_CHANNELS = {0: 1, 2: 3, 4: 2, 6: 4}  # PNG colour type -> samples per pixel


def _chunks(data: bytes):
    pos = len(_SIG)
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos : pos + 8])
        body = data[pos + 8 : pos + 8 + length]
        if len(body) != length:
            raise ValueError("truncated PNG chunk")
        yield kind, body
        pos += 12 + length


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = np.abs(p - a), np.abs(p - b), np.abs(p - c)
    return np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))


def _unfilter(raw: bytes, h: int, stride: int, bpp: int) -> np.ndarray:
    """Undo PNG's per-row filters. (h, stride) uint8.

    Average and Paeth predict each byte from the reconstructed left, up and upper-left bytes,
    so a row cannot be done in one vector step. Instead every pixel on an anti-diagonal
    r + i = k is reconstructed at once (its three neighbours lie on diagonals k - 1, k - 2):
    h + w vector steps for the whole image, whatever the filters, where a loop over pixels
    would take h * w Python steps (about 60 s for a 4096 x 4096 map).
    """
    rows = np.frombuffer(raw, dtype=np.uint8)[: h * (stride + 1)].reshape(h, stride + 1)
    kinds = rows[:, 0].astype(np.int32)
    if kinds.max(initial=0) > 4:
        raise ValueError(f"bad PNG filter type {int(kinds.max())}")
    if kinds.max(initial=0) <= 2:
        return _unfilter_rows(rows[:, 1:], kinds, bpp)
    w = stride // bpp
    line = rows[:, 1:].astype(np.int32).reshape(h, w, bpp)
    out = np.zeros((h + 1, w + 1, bpp), dtype=np.int32)  # a zero row above, a zero column left
    for k in range(h + w - 1):
        r = np.arange(max(0, k - w + 1), min(h, k + 1))
        i = k - r
        a, b, c = out[r + 1, i], out[r, i + 1], out[r, i]  # left, up, upper-left
        t = kinds[r][:, None]
        pred = np.select([t == 1, t == 2, t == 3, t == 4], [a, b, (a + b) >> 1, _paeth(a, b, c)], 0)
        out[r + 1, i + 1] = (line[r, i] + pred) & 255
    return out[1:, 1:].reshape(h, stride).astype(np.uint8)


# (bit depth, colour type) that pyspng decodes to exactly what Pillow or read_png16 give; it
# fails on 16-bit grey and grey+alpha, and adds an alpha channel to 16-bit RGB (dropped here)
_SPNG_MIN_8BIT = 1 << 20  # bytes: below this an 8-bit PNG goes to Pillow (pyspng's import costs ~20 ms)
_SPNG = {(8, 0): 1, (8, 2): 3, (8, 6): 4, (16, 2): 3, (16, 6): 4}


def read_png_fast(source) -> np.ndarray | None:
    """(H, W, C) uint8 or uint16 via pyspng for the PNG kinds it handles (a path or its bytes);
    None otherwise (not a PNG, pyspng not installed, a palette, a tRNS chunk, an odd kind), for
    the caller's fallback. Check the header against a pixel limit first, as for read_png16."""
    data = source if isinstance(source, (bytes, bytearray)) else Path(source).read_bytes()
    if not data.startswith(_SIG) or len(data) < 33 or data[12:16] != b"IHDR":
        return None
    depth, ctype = data[24], data[25]
    if depth == 8 and len(data) < _SPNG_MIN_8BIT:
        return None  # Pillow, imported anyway, is as quick on a small file; pyspng's import is not free
    try:
        import pyspng
    except ImportError:
        return None
    idat = data.find(b"IDAT")
    if (depth, ctype) not in _SPNG or data.find(b"tRNS", 0, idat) >= 0:
        return None
    try:
        px = pyspng.load(data)
    except (RuntimeError, ValueError):
        return None  # a corrupt file: the fallback words the error
    px = px.reshape(px.shape[0], px.shape[1], -1)[:, :, : _SPNG[(depth, ctype)]]
    return np.ascontiguousarray(px)


def _unfilter_rows(line: np.ndarray, kinds: np.ndarray, bpp: int) -> np.ndarray:
    """None, Sub and Up only (what write_png16 and many encoders write): Sub is a running sum
    along the row (uint8 wraps modulo 256, as the filter does), Up adds the row above, so each
    row is one vector step."""
    out = np.empty_like(line)
    h, stride = line.shape
    for r in range(h):
        cur = line[r]
        if kinds[r] == 1:
            cur = np.cumsum(cur.reshape(-1, bpp), axis=0, dtype=np.uint8).reshape(stride)
        elif kinds[r] == 2:
            cur = cur + (out[r - 1] if r else 0)
        out[r] = cur
    return out


def png_header(data: bytes):
    """(width, height, depth, colour type, compression, filter, interlace) of a PNG; None for
    another format."""
    if not data.startswith(_SIG):
        return None
    if data[12:16] != b"IHDR" or len(data) < 33:
        raise ValueError("PNG without IHDR")
    return struct.unpack(">IIBBBBB", data[16:29])


def read_png16(source) -> np.ndarray | None:
    """(H, W, C) uint16 for a non-interlaced 16-bit PNG (a path or its bytes); None for any other
    file. Check png_header's size against a pixel limit first: this allocates what the header says."""
    data = bytes(source) if isinstance(source, (bytes, bytearray)) else Path(source).read_bytes()
    head = png_header(data)
    if head is None:
        return None
    w, h, depth, ctype, _, _, interlace = head
    if depth != 16 or ctype not in _CHANNELS:
        return None
    if interlace:
        raise ValueError("interlaced 16-bit PNG is not supported")
    if w < 1 or h < 1:
        raise ValueError(f"PNG of {w}x{h} pixels")
    c = _CHANNELS[ctype]
    stride = w * c * 2
    # bounded: a small IDAT that inflates to gigabytes stops at what the header needs
    raw = zlib.decompressobj().decompress(
        b"".join(body for kind, body in _chunks(data) if kind == b"IDAT"), h * (stride + 1)
    )
    if len(raw) < h * (stride + 1):
        raise ValueError("truncated PNG image data")
    px = _unfilter(raw, h, stride, c * 2)
    return px.view(">u2").reshape(h, w, c).astype(np.uint16)


def write_png16(path, pixels: np.ndarray) -> None:
    """Write (H, W, C) uint16 with C in 1..4 as a 16-bit PNG (filter 0)."""
    px = np.asarray(pixels, dtype=np.uint16)
    if px.ndim == 2:
        px = px[:, :, None]
    h, w, c = px.shape
    ctype = {1: 0, 2: 4, 3: 2, 4: 6}[c]
    be = px.astype(">u2").reshape(h, w * c)
    raw = b"".join(b"\x00" + be[r].tobytes() for r in range(h))

    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    ihdr = struct.pack(">IIBBBBB", w, h, 16, ctype, 0, 0, 0)
    Path(path).write_bytes(_SIG + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
