"""Headless OpenGL contexts: EGL first, OSMesa as the fallback."""

from __future__ import annotations

import ctypes

import moderngl

from polarbump_gl.errors import ContextError, InputError
from polarbump_gl.gl import egl_devices

BACKENDS = ("auto", "egl", "osmesa")
_HINT = {
    "egl": "EGL needs libegl1, libegl-mesa0 and libgl1-mesa-dri",
    "osmesa": "OSMesa needs libosmesa6",
}

# OSMesa constants from GL/osmesa.h
_OSMESA_FORMAT, _OSMESA_RGBA = 0x22, 0x1908
_OSMESA_DEPTH_BITS, _OSMESA_PROFILE, _OSMESA_CORE_PROFILE = 0x30, 0x33, 0x34
_OSMESA_MAJOR, _OSMESA_MINOR = 0x36, 0x37


_LIBRARIES = {"egl": ("EGL", "libEGL.so.1"), "osmesa": ("OSMesa", "libOSMesa.so.8")}


def _library(backend: str):
    """The backend's shared library, loaded (ctypes.CDLL); OSError when it is not installed."""
    short, soname = _LIBRARIES[backend]
    try:  # the soname first: find_library runs ldconfig in a subprocess (8 ms, and its import)
        return ctypes.CDLL(soname)
    except OSError:
        from ctypes.util import find_library

        return ctypes.CDLL(find_library(short) or soname)


def backend_missing(backend: str) -> str | None:
    """None when the backend's library loads; else what to install (for skips and messages)."""
    try:
        _library(backend)
        return None
    except OSError:
        return f"no {backend} library on this machine: {_HINT[backend]}"


class _OSMesa:
    """An OSMesa context made current on a 1x1 buffer; moderngl renders into its own FBOs."""

    def __init__(self):
        lib = _library("osmesa")
        lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
        lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_int]
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
        attrs = (ctypes.c_int * 11)(
            _OSMESA_FORMAT,
            _OSMESA_RGBA,
            _OSMESA_DEPTH_BITS,
            24,
            _OSMESA_PROFILE,
            _OSMESA_CORE_PROFILE,
            _OSMESA_MAJOR,
            3,
            _OSMESA_MINOR,
            3,
            0,
        )
        self.ctx = lib.OSMesaCreateContextAttribs(attrs, None)
        if not self.ctx:
            raise OSError("OSMesaCreateContextAttribs failed")
        self.buf = (ctypes.c_ubyte * 4)()
        if not lib.OSMesaMakeCurrent(self.ctx, self.buf, 0x1401, 1, 1):  # GL_UNSIGNED_BYTE
            raise OSError("OSMesaMakeCurrent failed")
        self.lib = lib

    def load(self, name: str) -> int:
        return self.lib.OSMesaGetProcAddress(name.encode()) or 0

    def __enter__(self):  # moderngl's Context.__enter__ calls this: make the context current again
        self.lib.OSMesaMakeCurrent(self.ctx, self.buf, 0x1401, 1, 1)
        return self

    def __exit__(self, *exc):
        pass

    def release(self):
        pass


def _egl(device: int | None = None) -> moderngl.Context:
    return egl_devices.create_egl_context(device, require=330)


def _osmesa() -> moderngl.Context:
    loader = _OSMesa()
    moderngl.init_context(loader=loader)  # returns None in moderngl 5.x; the context is stored
    ctx = moderngl.get_context()
    ctx._osmesa_loader = loader  # type: ignore[attr-defined]  # keeps the ctypes context alive with the moderngl one
    return ctx


def create_context(backend: str = "auto", egl_device: int | None = None) -> moderngl.Context:
    """`egl_device`: an EGL device index (see egl_devices.py; None = POLARBUMP_EGL_DEVICE or the
    first hardware device)."""
    if backend not in BACKENDS:
        raise InputError("--backend", f"unknown backend {backend!r}; choose from {', '.join(BACKENDS)}")
    order = ("egl", "osmesa") if backend == "auto" else (backend,)
    failures = []
    for name in order:
        try:
            ctx = _egl(egl_device) if name == "egl" else _osmesa()
            ctx.backend_name = name  # type: ignore[attr-defined]  # ours: which backend made it
            return ctx
        except InputError:  # a bad --egl-device / POLARBUMP_EGL_DEVICE is the user's, not the backend's
            raise
        except Exception as err:  # each backend fails in its own way: OSError, moderngl.Error...
            failures.append(f"{name}: {str(err).splitlines()[0] if str(err) else type(err).__name__}")
    hints = "; ".join(_HINT[n] for n in order)
    raise ContextError(f"no OpenGL context ({' | '.join(failures)}). On Debian: {hints}")


def describe(ctx: moderngl.Context) -> str:
    """'egl: RENDERER | VERSION | VENDOR | GL 4.5 | EGL device 0 of 1, ...': the GPU, the driver, the GL."""
    info = ctx.info
    device = egl_devices.describe_device(ctx)
    gl = f"GL {ctx.version_code // 100}.{ctx.version_code % 100 // 10}"
    text = f"{getattr(ctx, 'backend_name', '?')}: {info['GL_RENDERER']} | {info['GL_VERSION']} | {info['GL_VENDOR']} | {gl}"
    return text + (f" | EGL {device}" if device else "")
