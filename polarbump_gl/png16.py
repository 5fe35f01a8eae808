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
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length:
            raise ValueError("truncated PNG chunk")
        yield kind, body
        pos += 12 + length


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = np.abs(p - a), np.abs(p - b), np.abs(p - c)
    return np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))


def _unfilter(raw: bytes, h: int, stride: int, bpp: int) -> np.ndarray:
    rows = np.frombuffer(raw, dtype=np.uint8)[: h * (stride + 1)].reshape(h, stride + 1)
    out = np.zeros((h, stride), dtype=np.int32)
    prev = np.zeros(stride, dtype=np.int32)
    for r in range(h):  # each row depends on the previous one
        kind, line = rows[r, 0], rows[r, 1:].astype(np.int32)
        if kind == 0:
            cur = line
        elif kind == 2:
            cur = (line + prev) & 255
        elif kind == 1:  # Sub: a running sum per byte lane
            lanes = line.reshape(-1, bpp)
            cur = (np.cumsum(lanes, axis=0) & 255).reshape(-1)
        elif kind in (3, 4):  # Average, Paeth: a loop over pixels, vectorised over the bpp lanes
            cur = line.copy()
            left = np.zeros(bpp, dtype=np.int32)
            up_left = np.zeros(bpp, dtype=np.int32)
            for i in range(0, stride, bpp):
                up = prev[i:i + bpp]
                pred = (left + up) >> 1 if kind == 3 else _paeth(left, up, up_left)
                left = (cur[i:i + bpp] + pred) & 255
                cur[i:i + bpp] = left
                up_left = up
        else:
            raise ValueError(f"bad PNG filter type {kind}")
        out[r] = cur
        prev = cur
    return out.astype(np.uint8)


def read_png16(path) -> np.ndarray | None:
    """(H, W, C) uint16 for a non-interlaced 16-bit PNG; None for any other file."""
    data = Path(path).read_bytes()
    if not data.startswith(_SIG):
        return None
    chunks = list(_chunks(data))
    if not chunks or chunks[0][0] != b"IHDR":
        raise ValueError("PNG without IHDR")
    w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    if depth != 16 or ctype not in _CHANNELS:
        return None
    if interlace:
        raise ValueError("interlaced 16-bit PNG is not supported")
    c = _CHANNELS[ctype]
    raw = zlib.decompress(b"".join(body for kind, body in chunks if kind == b"IDAT"))
    stride = w * c * 2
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
    Path(path).write_bytes(_SIG + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 6))
                           + chunk(b"IEND", b""))
