"""EGL devices: list them (EGL_EXT_device_enumeration), tell hardware from software, pick one.

A machine with a GPU driver and Mesa both installed has several EGL devices, and the first
is not always the GPU; glcontext opens device 0 unless told otherwise. The choice, in order:
the --egl-device option, the POLARBUMP_EGL_DEVICE variable, glcontext's own
GLCONTEXT_DEVICE_INDEX, and otherwise the first hardware device (the first device when all
are software).
"""

from __future__ import annotations

import ctypes
import os
import re
from contextlib import contextmanager
from dataclasses import dataclass

import moderngl

from polarbump_gl.errors import InputError

ENV = "POLARBUMP_EGL_DEVICE"
GLCONTEXT_ENV = "GLCONTEXT_DEVICE_INDEX"  # read by glcontext itself; it overrides any argument

# EGL tokens (EGL/eglext.h)
_EGL_EXTENSIONS = 0x3055
_EGL_VENDOR = 0x3053
_EGL_DRM_DEVICE_FILE_EXT = 0x3233
_EGL_DRM_RENDER_NODE_FILE_EXT = 0x3377
_EGL_RENDERER_EXT = 0x335F

# GL_RENDERER / EGL device names of rasterisers that run on the CPU
_SOFTWARE = re.compile(r"llvmpipe|softpipe|swrast|software rasterizer|swiftshader|lavapipe", re.IGNORECASE)


def is_software_renderer(name: str | None) -> bool:
    """True for a CPU rasteriser's GL_RENDERER string (Mesa llvmpipe / softpipe / swrast...)."""
    return name is not None and _SOFTWARE.search(name) is not None


@dataclass(frozen=True)
class EglDevice:
    index: int
    extensions: tuple[str, ...] = ()
    drm_file: str | None = None
    vendor: str | None = None  # EGL_EXT_device_query_name, where the driver has it
    renderer: str | None = None

    @property
    def software(self) -> bool:
        return "EGL_MESA_device_software" in self.extensions or is_software_renderer(self.renderer)

    def label(self) -> str:
        name = " ".join(x for x in (self.vendor, self.renderer) if x)
        if not name:
            name = "Mesa software device" if "EGL_MESA_device_software" in self.extensions else "unnamed device"
        kind = "software" if self.software else "hardware"
        return f"{name} ({kind}{', ' + self.drm_file if self.drm_file else ''})"


def _load_egl(libegl: str | None):
    """libEGL: the given name, else the soname, else what find_library finds (it runs ldconfig
    in a subprocess, so only when the soname does not load)."""
    try:
        return ctypes.CDLL(libegl or "libEGL.so.1")
    except OSError:
        if libegl:
            return None
    from ctypes.util import find_library

    try:
        return ctypes.CDLL(find_library("EGL") or "libEGL.so.1")
    except OSError:
        return None


def list_devices(libegl: str | None = None) -> list[EglDevice]:
    """Every EGL device, in eglQueryDevicesEXT order (the order glcontext's device_index counts).
    [] where libEGL or the device extensions are missing."""
    egl = _load_egl(libegl)
    if egl is None:
        return []
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    egl.eglQueryString.restype = ctypes.c_char_p
    egl.eglQueryString.argtypes = [ctypes.c_void_p, ctypes.c_int]
    client = (egl.eglQueryString(None, _EGL_EXTENSIONS) or b"").decode().split()
    if "EGL_EXT_device_enumeration" not in client and "EGL_EXT_device_base" not in client:
        return []
    query_addr = egl.eglGetProcAddress(b"eglQueryDevicesEXT")
    string_addr = egl.eglGetProcAddress(b"eglQueryDeviceStringEXT")
    if not query_addr or not string_addr:
        return []
    query = ctypes.CFUNCTYPE(
        ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_int)
    )(query_addr)
    string = ctypes.CFUNCTYPE(ctypes.c_char_p, ctypes.c_void_p, ctypes.c_int)(string_addr)
    count = ctypes.c_int(0)
    if not query(0, None, ctypes.byref(count)) or count.value <= 0:
        return []
    handles = (ctypes.c_void_p * count.value)()
    if not query(count.value, handles, ctypes.byref(count)):
        return []

    def text(handle, token) -> str | None:
        raw = string(handle, token)
        return raw.decode(errors="replace") if raw else None

    out = []
    for i in range(count.value):
        h = handles[i]
        ext = tuple((text(h, _EGL_EXTENSIONS) or "").split())
        drm = text(h, _EGL_DRM_DEVICE_FILE_EXT) if "EGL_EXT_device_drm" in ext else None
        if drm is None and "EGL_EXT_device_drm_render_node" in ext:
            drm = text(h, _EGL_DRM_RENDER_NODE_FILE_EXT)
        named = "EGL_EXT_device_query_name" in ext  # asking without it is an EGL error
        out.append(
            EglDevice(
                i,
                ext,
                drm,
                text(h, _EGL_VENDOR) if named else None,
                text(h, _EGL_RENDERER_EXT) if named else None,
            )
        )
    return out


def parse_index(value, source: str) -> int:
    """A device index from the option or a variable; InputError naming `source` otherwise."""
    try:
        index = int(str(value).strip())
    except ValueError:
        raise InputError(source, f"EGL device must be a whole number, got {value!r}") from None
    if index < 0:
        raise InputError(source, f"EGL device must be 0 or more, got {index}")
    return index


def requested(option: int | None = None, environ=None) -> tuple[int | None, str]:
    """(index asked for or None, where it came from)."""
    env = os.environ if environ is None else environ
    if option is not None:
        return parse_index(option, "--egl-device"), "--egl-device"
    for var in (ENV, GLCONTEXT_ENV):
        if env.get(var, "").strip():
            return parse_index(env[var], var), var
    return None, "default"


def choose(devices: list[EglDevice], index: int | None = None, source: str = "--egl-device") -> int:
    """The device to open: `index` if given (checked against the list when there is one),
    else the first hardware device, else 0."""
    if index is not None:
        if devices and index >= len(devices):
            names = "; ".join(f"{d.index}: {d.label()}" for d in devices)
            raise InputError(source, f"EGL device {index} does not exist; this machine has {len(devices)} ({names})")
        return index
    for d in devices:
        if not d.software:
            return d.index
    return 0


@contextmanager
def _without(var: str):
    """glcontext reads GLCONTEXT_DEVICE_INDEX over its argument: hide it while the chosen index is used."""
    saved = os.environ.pop(var, None)
    try:
        yield
    finally:
        if saved is not None:
            os.environ[var] = saved


def create_egl_context(option: int | None = None, require: int = 330):
    """A standalone moderngl context on the chosen EGL device, with .egl_device and .egl_devices set."""
    index, source = requested(option)
    devices = list_devices()
    chosen = choose(devices, index, source)
    with _without(GLCONTEXT_ENV):
        # moderngl's stub types **settings as dicts; glcontext takes these two as they are
        ctx = moderngl.create_context(standalone=True, backend="egl", require=require, device_index=chosen)  # type: ignore[arg-type]
    ctx.egl_device = chosen  # type: ignore[attr-defined]  # ours, on moderngl's context: which device
    ctx.egl_devices = devices  # type: ignore[attr-defined]
    return ctx


def describe_device(ctx) -> str:
    """'device 1 of 2, NVIDIA ... (hardware, /dev/dri/card1)', or '' for a context not made here."""
    index = getattr(ctx, "egl_device", None)
    if index is None:
        return ""
    devices = getattr(ctx, "egl_devices", [])
    if index < len(devices):
        return f"device {index} of {len(devices)}, {devices[index].label()}"
    return f"device {index}"


def identity(ctx) -> dict:
    """What the benchmark's machine line says of the GL: the GPU, the driver, the GL version, the device."""
    info = ctx.info
    renderer = info.get("GL_RENDERER", "?")
    return {
        "gl_vendor": info.get("GL_VENDOR", "?"),
        "gl_core": f"{ctx.version_code // 100}.{ctx.version_code % 100 // 10}",
        "gl_software": is_software_renderer(renderer),
        "gl_backend": getattr(ctx, "backend_name", "?"),
        "egl_device": describe_device(ctx) or None,
    }
