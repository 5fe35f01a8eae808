"""What --resume trusts: a frame under its final name counts as done only when it is a whole
PNG of the item's size (and its .npy, when asked for, holds a whole float32 frame of that size).

Frames are written under a temporary name and renamed, but a file under its final name can
still be short: a crash after the rename and before the data reached the disk (no fsync), a
copy cut off, a frame from a run with another --size. Those are rendered again."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image


def png_complete(path: Path, size: tuple[int, int]) -> bool:
    """A readable RGB PNG of `size` (w, h) whose chunks are all there with good CRCs.

    Image.verify walks every chunk to IEND and checks its CRC without inflating the pixels:
    0.35 ms for a 1920x1080 frame against 15 ms for a full decode (measured here), and a cut
    file fails it ("Truncated File Read")."""
    try:
        with Image.open(path) as im:
            if im.format != "PNG" or im.size != tuple(size) or im.mode != "RGB":
                return False
            im.verify()
    except (OSError, SyntaxError, ValueError):  # PIL raises all three for broken files
        return False
    return True


# np.save writes version 1.0 (2.0 for a header past 64 KiB): both have public readers
_HEADERS = {(1, 0): np.lib.format.read_array_header_1_0, (2, 0): np.lib.format.read_array_header_2_0}


def npy_complete(path: Path, size: tuple[int, int]) -> bool:
    """A .npy whose header says float32 (h, w, 3) and whose length holds all of that data."""
    w, h = size
    try:
        with open(path, "rb") as f:
            read = _HEADERS.get(np.lib.format.read_magic(f))
            if read is None:
                return False
            shape, _, dtype = read(f)
            data_start = f.tell()
            f.seek(0, 2)
            length = f.tell()
    except (OSError, ValueError):
        return False
    whole = data_start + h * w * 3 * np.dtype(np.float32).itemsize
    return shape == (h, w, 3) and dtype == np.float32 and length == whole


def frame_complete(png: Path, npy: Path | None, size: tuple[int, int]) -> bool:
    """True when --resume may skip this frame."""
    return png_complete(png, size) and (npy is None or npy_complete(npy, size))
