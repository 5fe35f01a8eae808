"""Textures with their mipmap levels built on the CPU, in float32, and uploaded level by level;
a map of GPU_MIN_TEXELS or more gets glGenerateMipmap instead (build_mipmaps).

glGenerateMipmap costs llvmpipe a blit-shader compile on its first call in a process (0.17 s
on a 256^2 map, measured) and then runs the blit on the CPU anyway (0.8 s per 4096^2 float
map); the same pyramid in NumPy takes 6 ms for 256^2. Each level is what llvmpipe's blit
gives: the 2x2 mean where a side halves exactly, and where it is odd a linear sample at each
new texel's centre (within 1 float32 ulp on even sides and 1.1e-5 on odd ones against
glGenerateMipmap, measured: far below one 8-bit level). moderngl allocates level 0 only, so the
other levels are defined with glTexImage2D, called through the context's own function loader;
a context without one gets glGenerateMipmap.

From GPU_MIN_TEXELS texels the blit is the faster (measured at 4096^2 in one process on 2
loaded cores, lab/jobs/mipmap_choice.py, docs/jobs.md: 0.51 s against the CPU pyramid's 2.0 s for an
8-bit sRGB map, 0.94 against 1.19 s for a float32 one), and its compile is paid back; its levels
are within 1 8-bit level of the CPU's on sRGB maps (the blit averages in linear light too) and
1.2e-7 on float ones. Maps up to 2048^2 (the default scene's 256^2, the third-party assets'
2048^2) stay on the CPU, so the goldens are unchanged.

sRGB colour maps (uint8 texels) are stored as GL_SRGB8 / GL_SRGB8_ALPHA8, which the GPU decodes
to linear before filtering; their levels are averaged in linear light and encoded back to sRGB.
"""

from __future__ import annotations

import ctypes

import moderngl
import numpy as np

from polarbump_gl.formats.output.frame import encode_srgb8
from polarbump_gl.formats.srgb import SRGB8_LINEAR
from polarbump_gl.parallel_rows import for_bands

GL_TEXTURE_2D, GL_UNPACK_ALIGNMENT = 0x0DE1, 0x0CF5
GL_FLOAT, GL_UNSIGNED_BYTE = 0x1406, 0x1401
PIXEL_FORMAT = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}  # RED, RG, RGB, RGBA
FLOAT_INTERNAL = {1: 0x822E, 2: 0x8230, 3: 0x8815, 4: 0x8814}  # R32F, RG32F, RGB32F, RGBA32F
SRGB_INTERNAL = {3: 0x8C41, 4: 0x8C43}  # SRGB8, SRGB8_ALPHA8
SRGB8_TO_LINEAR = SRGB8_LINEAR.astype(np.float32)  # the one table (formats/srgb.py), in float32
GPU_MIN_TEXELS = 1 << 23  # 4096 x 2048 and up: glGenerateMipmap (module docstring)


def _halve_axis(a: np.ndarray, axis: int) -> np.ndarray:
    m = a.shape[axis]
    if m == 1:
        return a
    n = m // 2
    if m == 2 * n:
        even, odd = [slice(None)] * a.ndim, [slice(None)] * a.ndim
        even[axis], odd[axis] = slice(0, m, 2), slice(1, m, 2)
        out = a[tuple(even)] + a[tuple(odd)]
        out *= np.float32(0.5)
        return out
    # odd side: the blit's linear sample at each new texel's centre, in old texel units
    pos = (np.arange(n) + 0.5) * (m / n) - 0.5
    i0 = np.floor(pos).astype(np.intp)
    f = (pos - i0).astype(np.float32)
    shape = [1] * a.ndim
    shape[axis] = n
    f = f.reshape(shape)
    lo, hi = np.take(a, i0, axis), np.take(a, np.minimum(i0 + 1, m - 1), axis)
    return lo * (np.float32(1.0) - f) + hi * f


def _halve_whole(a: np.ndarray) -> np.ndarray:
    return _halve_axis(_halve_axis(a, 1), 0)


_BAND_TEXELS = 1 << 16  # texels of level 0 per band: the temporaries stay in cache


def halve(a: np.ndarray, decode=None) -> np.ndarray:
    """The next mipmap level of (H, W, C) float32: each side halved (rounded down, at least 1).
    `decode`, when given, maps a band of `a` to float32 first (sRGB texels to linear), so the
    decoded level 0 is never held whole. An even height is worked in bands of row pairs, on
    every core (parallel_rows.py); each output texel is the same sum either way."""
    h, w = a.shape[:2]
    decode = decode or (lambda x: x)
    if h % 2 or h * w < 4 * _BAND_TEXELS:
        return _halve_whole(decode(a))
    first = _halve_whole(decode(a[:2]))
    out = np.empty((h // 2,) + first.shape[1:], np.float32)

    def work(start: int, stop: int) -> None:
        out[start // 2 : stop // 2] = _halve_whole(decode(a[start:stop]))

    for_bands(work, h, max(2, (_BAND_TEXELS // w) & ~1))  # an even number of rows
    return out


def pyramid(level0: np.ndarray, decode=None) -> list[np.ndarray]:
    """Levels 1 .. down to 1x1 of a (H, W, C) map (level 0 not included), float32; `decode`
    as for halve, applied to level 0 only."""
    if level0.shape[0] == 1 and level0.shape[1] == 1:
        return []
    out = [halve(level0, decode)]
    while out[-1].shape[0] > 1 or out[-1].shape[1] > 1:
        out.append(halve(out[-1]))
    return out


def _loader(ctx: moderngl.Context):
    """glTexImage2D and glPixelStorei of ctx's GL, or None where they cannot be reached."""
    load = getattr(getattr(ctx.mglo, "_context", None), "load", None)
    if load is None:
        return None
    try:
        tex_image, store = load("glTexImage2D"), load("glPixelStorei")
    except Exception:  # a loader that does not know the name: use glGenerateMipmap
        return None
    if not tex_image or not store:
        return None
    uint, sint = ctypes.c_uint, ctypes.c_int
    image = ctypes.CFUNCTYPE(None, uint, sint, sint, sint, sint, sint, uint, uint, ctypes.c_void_p)(tex_image)
    return image, ctypes.CFUNCTYPE(None, uint, sint)(store)


def _upload_levels(tex: moderngl.Texture, levels: list[np.ndarray], internal: int, gl_type: int) -> bool:
    """Define levels 1.. of tex (row 0 = top of the image in each array); False if it cannot."""
    funcs = _loader(tex.ctx)
    if funcs is None:
        return False
    tex_image, store = funcs
    # glTexImage2D addresses the active unit's GL_TEXTURE_2D: bind tex to the unit moderngl
    # keeps for its own uploads (the draw's units 0.. are left as they are)
    tex.use(tex.ctx.default_texture_unit)
    store(GL_UNPACK_ALIGNMENT, 1)
    for k, lv in enumerate(levels, start=1):
        rows = np.ascontiguousarray(lv[::-1])  # GL's row 0 is the bottom
        h, w, c = rows.shape
        tex_image(GL_TEXTURE_2D, k, internal, w, h, 0, PIXEL_FORMAT[c], gl_type, rows.ctypes.data)
    return True


def build_float_mipmaps(tex: moderngl.Texture, level0: np.ndarray) -> None:
    """Levels 1.. of a float32 texture whose level 0 is `level0` (row 0 = top)."""
    a = np.asarray(level0, dtype=np.float32)
    if not _upload_levels(tex, pyramid(a), FLOAT_INTERNAL[a.shape[2]], GL_FLOAT):
        tex.build_mipmaps()


def srgb_texture(ctx: moderngl.Context, texels: np.ndarray) -> moderngl.Texture:
    """(H, W, 3 or 4) uint8 sRGB-encoded texels, row 0 = top, as an sRGB texture without
    mipmaps: the GPU decodes each texel to linear before it filters."""
    h, w, c = texels.shape
    return ctx.texture((w, h), c, np.ascontiguousarray(texels[::-1]), dtype="f1", internal_format=SRGB_INTERNAL[c])


def build_srgb_mipmaps(tex: moderngl.Texture, texels: np.ndarray) -> None:
    """Levels 1.. of srgb_texture(texels): averaged in linear light, encoded back to sRGB
    (alpha, which is linear, averaged as it is)."""
    c = texels.shape[2]
    levels = [encode_srgb8(lv) for lv in pyramid(texels[:, :, :3], SRGB8_TO_LINEAR.__getitem__)]
    if c == 4:
        alpha = pyramid(texels[:, :, 3:], lambda t: t.astype(np.float32) / np.float32(255.0))
        levels = [np.dstack([lv, np.rint(a * 255.0).astype(np.uint8)]) for lv, a in zip(levels, alpha)]
    if not _upload_levels(tex, levels, SRGB_INTERNAL[c], GL_UNSIGNED_BYTE):
        tex.build_mipmaps()


def build_mipmaps(tex: moderngl.Texture, level0: np.ndarray) -> None:
    """Levels 1.. of `tex` (level 0 `level0`, uint8 sRGB or float32): glGenerateMipmap for a
    map of GPU_MIN_TEXELS or more, else the CPU pyramid."""
    if level0.shape[0] * level0.shape[1] >= GPU_MIN_TEXELS:
        tex.build_mipmaps()
    elif level0.dtype == np.uint8:
        build_srgb_mipmaps(tex, level0)
    else:
        build_float_mipmaps(tex, level0)
