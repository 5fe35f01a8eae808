"""16-bit PNG read/write: Pillow truncates 16-bit RGB PNGs to 8 bits, so we decode them ourselves."""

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


def _header(data: bytes):
    if not data.startswith(_SIG):
        return None
    if data[12:16] != b"IHDR" or len(data) < 33:
        raise ValueError("PNG without IHDR")
    return struct.unpack(">IIBBBBB", data[16:29])


def png16_size(data: bytes) -> tuple[int, int] | None:
    """(width, height) from the header of a 16-bit PNG that read_png16 decodes; None otherwise."""
    head = _header(data)
    if head is None or head[2] != 16 or head[3] not in _CHANNELS:
        return None
    return head[0], head[1]


def read_png16(source) -> np.ndarray | None:
    """(H, W, C) uint16 for a non-interlaced 16-bit PNG (a path or its bytes); None for any other
    file. Check png16_size against a pixel limit first: this allocates what the header says."""
    data = source if isinstance(source, (bytes, bytearray)) else Path(source).read_bytes()
    head = _header(data)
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
