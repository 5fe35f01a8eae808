"""A rendered frame written: its 8-bit sRGB PNG (the encoder reads formats/srgb.py's level edges)
and its linear float32 NPY."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl import budget
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.formats.srgb import CELL_LEVEL, ENCODE_CELLS, NEXT_EDGE, NEXT_EDGE32, srgb_to_linear
from polarbump_gl.progress import Stage


def to_srgb8(color: np.ndarray, mask: np.ndarray, background=(0.12, 0.12, 0.14)) -> np.ndarray:
    """(H, W, 3) linear float -> uint8 sRGB; uncovered pixels get `background` (sRGB, 0..1).
    NaN counts as 0 and +-Inf as 1 or 0, as np.nan_to_num then the clip would give. float32
    frames are worked in float32 (every step is exact there: the clip, the power-of-two scale
    to a cell and the comparison with float32 edges), float64 in float64."""
    out = encode_srgb8(color)
    out[~mask] = np.clip(np.rint(np.asarray(background, dtype=np.float64) * 255.0), 0, 255)
    return out


def frame_srgb8(frame, background=(0.12, 0.12, 0.14)) -> np.ndarray:
    """A Frame's 8-bit pixels: (H, W, 3) sRGB over `background` (sRGB, 0..1), or with
    background None (--background none) (H, W, 4) RGBA with coverage as alpha (straight, not
    premultiplied: a thumbnail over any page). A one-sample frame is to_srgb8 exactly; an MSAA
    frame (frame.coverage) is blended in linear light, its colour being premultiplied."""
    coverage = getattr(frame, "coverage", None)
    if background is not None and coverage is None:
        return to_srgb8(frame.color, frame.mask, background)
    a = (frame.mask.astype(np.float32) if coverage is None else coverage)[..., None]
    color = np.where(frame.mask[..., None], frame.color, 0.0)
    if background is None:
        straight = color / np.where(a > 0, a, 1.0) if coverage is not None else color
        alpha = np.clip(np.rint(a * 255.0), 0, 255).astype(np.uint8)
        return np.concatenate([encode_srgb8(straight.astype(np.float32)), alpha], axis=2)
    bg = srgb_to_linear(np.asarray(background, dtype=np.float64)).astype(np.float32)
    return encode_srgb8((color + (1.0 - a) * bg).astype(np.float32))


def encode_srgb8(color: np.ndarray) -> np.ndarray:
    """Linear float -> uint8 sRGB levels, exactly rint(srgb(c) * 255) of the clipped value."""
    linear = np.asarray(color)
    if linear.dtype != np.float32:
        linear = linear.astype(np.float64, copy=False)
    c = np.fmax(linear, 0.0, dtype=linear.dtype)  # fmax ignores NaN: NaN -> 0
    np.fmin(c, 1.0, out=c)
    cell = (c * ENCODE_CELLS).astype(np.int32)
    np.minimum(cell, ENCODE_CELLS - 1, out=cell)
    level = CELL_LEVEL[cell]
    edges = NEXT_EDGE32 if c.dtype == np.float32 else NEXT_EDGE
    out = level + (c >= edges[level])
    return out.astype(np.uint8, copy=False)


# zlib level of the frames written: measured on the default run's three PNGs and a textured
# 800x600 frame (docs/jobs.md), level 2 writes within 1 % of Pillow's default 6 on rendered
# frames (11 % more on a busy texture) in 0.55x its time; 9 saves 4 % in 5x the time.
PNG_LEVEL = 2


def save_png(path, pixels: np.ndarray) -> Path:
    """Write an 8-bit PNG atomically (files.write_atomic: never over an input file)."""
    try:
        return write_atomic(path, lambda tmp: Image.fromarray(pixels).save(tmp, format="PNG", compress_level=PNG_LEVEL))
    except MemoryError:  # on PngQueue's thread too, where no Stage is open
        raise budget.out_of_memory(f"writing {Path(path).name}") from None


def save_npy(path, array: np.ndarray) -> Path:
    """Write an array as .npy atomically (files.write_atomic: never over an input file)."""
    return write_atomic(path, lambda tmp: np.save(tmp, array))


def save_frame(
    frame, png, npy=None, background=(0.12, 0.12, 0.14), write_png: Callable[[Path, np.ndarray], object] = save_png
) -> np.ndarray:
    """A rendered Frame as its 8-bit sRGB PNG (RGBA with background None: frame_srgb8) and, when
    `npy` is given, its linear float32 frame with NaN background (an MSAA frame's edge pixels
    premultiplied by their coverage): what render.py, turntables and batches write per frame.
    Returns the PNG's pixels, for a caller that compares frames in 8-bit sRGB. `write_png`
    (path, pixels) writes the PNG: save_png by default, png_queue.PngQueue.put in the background.

    A frame whose covered pixels are not all finite is refused, not written: NaN or Inf there
    means a value (an option, a material's Kd/Ks/baseColorFactor) overflowed float32."""
    h, w = frame.mask.shape
    with Stage(f"encoding and writing a {w}x{h} frame", show=False):  # names the stage of a MemoryError
        check_finite(frame, png)
        pixels = frame_srgb8(frame, background)
        write_png(png, pixels)
        if npy is not None:
            save_npy(npy, frame.with_background(np.nan))
    return pixels


def check_finite(frame, where) -> None:
    covered = np.asarray(frame.color)[np.asarray(frame.mask)]
    bad = int((~np.isfinite(covered)).any(axis=-1).sum())
    if bad:
        raise InputError(
            where,
            f"{bad} of {len(covered)} covered pixels came out NaN or Inf: a light or material value "
            "(--ks, --kd, --ambient, --light-intensity, Kd/Ks, baseColorFactor) overflows float32; nothing written",
        )
