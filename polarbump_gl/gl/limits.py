"""What the GL context says it can hold, asked before anything is allocated.

The render target (float RGBA colour textures and a depth renderbuffer) and every texture upload
are checked against the context's own limits: GL_MAX_TEXTURE_SIZE, GL_MAX_RENDERBUFFER_SIZE and
GL_MAX_VIEWPORT_DIMS per side, and then GL_PROXY_TEXTURE_2D, GL's own "would this texture fit"
query, which also answers for limits that no GL_MAX_* names: llvmpipe refuses any texture over
its byte limit (so a 16384x8192 float RGBA target, 2 GiB, within every per-side limit, made an
incomplete framebuffer). A refusal is one InputError naming the limit and the context's value.
The proxy query goes through the backend's GetProcAddress (EGL or OSMesa); where neither has a
current context the per-side limits are all that is checked.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools

import moderngl

from polarbump_gl.errors import InputError

_PROXY_TEXTURE_2D, _TEXTURE_WIDTH = 0x8064, 0x1000
_FLOAT = 0x1406
_FORMATS = {1: (0x822E, 0x1903), 2: (0x8230, 0x8227), 3: (0x8815, 0x1907), 4: (0x8814, 0x1908)}  # R/RG/RGB/RGBA32F
_PROCS: dict = {}


class Limits:
    """The per-side limits of one context, read once from ctx.info."""

    def __init__(self, ctx: moderngl.Context) -> None:
        info = ctx.info
        self.ctx = ctx
        self.renderer = str(info.get("GL_RENDERER", "?"))
        self.texture = int(info["GL_MAX_TEXTURE_SIZE"])
        self.renderbuffer = int(info["GL_MAX_RENDERBUFFER_SIZE"])
        self.viewport = tuple(int(v) for v in info["GL_MAX_VIEWPORT_DIMS"])

    def check_target(self, size: tuple[int, int]) -> None:
        """The offscreen target of `size` fits: per side, then the proxy query for its colour texture."""
        w, h = size
        for name, (mw, mh) in (
            ("GL_MAX_TEXTURE_SIZE", (self.texture, self.texture)),
            ("GL_MAX_RENDERBUFFER_SIZE", (self.renderbuffer, self.renderbuffer)),
            ("GL_MAX_VIEWPORT_DIMS", self.viewport),
        ):
            if w > mw or h > mh:
                value = f"{mw}x{mh}" if name == "GL_MAX_VIEWPORT_DIMS" else str(mw)
                raise InputError(f"frame size {w}x{h}", f"over this GL context's {name} ({value}, {self.renderer})")
        self._proxy(w, h, 4, f"frame size {w}x{h}", "its float RGBA target")

    def check_texture(self, w: int, h: int, channels: int, what: str) -> None:
        if w > self.texture or h > self.texture:
            raise InputError(what, f"{w}x{h} is over this GL context's GL_MAX_TEXTURE_SIZE ({self.texture})")
        self._proxy(w, h, channels, what, "its float texture")

    def _proxy(self, w: int, h: int, channels: int, source: str, thing: str) -> None:
        procs = _gl_procs()
        if procs is None:
            return
        tex_image, get_level = procs
        internal, fmt = _FORMATS[channels]
        tex_image(_PROXY_TEXTURE_2D, 0, internal, w, h, 0, fmt, _FLOAT, None)
        width = ctypes.c_int(-1)
        get_level(_PROXY_TEXTURE_2D, 0, _TEXTURE_WIDTH, ctypes.byref(width))
        if width.value == 0:
            gib = w * h * channels * 4 / 2**30
            raise InputError(
                source,
                f"this GL context ({self.renderer}) cannot hold {thing} ({gib:.1f} GiB): its GL_PROXY_TEXTURE_2D "
                f"query answers 0 (GL_MAX_TEXTURE_SIZE {self.texture}); use a smaller size",
            )


@functools.cache
def _library(soname: str) -> ctypes.CDLL | None:
    """The library, loaded once: find_library runs ldconfig (6 ms a call), once per texture before."""
    try:
        return ctypes.CDLL(ctypes.util.find_library(soname) or f"lib{soname}.so.1")
    except OSError:
        return None


def _current_proc_address():
    """GetProcAddress of the backend whose context is current (EGL, else OSMesa), or None."""
    for soname, current, gpa in (
        ("EGL", "eglGetCurrentContext", "eglGetProcAddress"),
        ("OSMesa", "OSMesaGetCurrentContext", "OSMesaGetProcAddress"),
    ):
        lib = _library(soname)
        try:
            get_current, proc = getattr(lib, current), getattr(lib, gpa)
        except AttributeError:  # None included: the library is not there
            continue
        get_current.restype = ctypes.c_void_p
        if get_current():
            proc.restype, proc.argtypes = ctypes.c_void_p, [ctypes.c_char_p]
            return proc
    return None


def _gl_procs():
    """(glTexImage2D, glGetTexLevelParameteriv) of the current context, or None (asked once per process
    and backend: the entry points of one driver do not change)."""
    proc = _current_proc_address()
    if proc is None:
        return None
    key = ctypes.cast(proc, ctypes.c_void_p).value
    if key not in _PROCS:
        tex, get = proc(b"glTexImage2D"), proc(b"glGetTexLevelParameteriv")
        args = (ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_uint)
        _PROCS[key] = (
            None
            if not (tex and get)
            else (
                ctypes.CFUNCTYPE(None, *args, ctypes.c_uint, ctypes.c_void_p)(tex),
                ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.POINTER(ctypes.c_int))(get),
            )
        )
    return _PROCS[key]
