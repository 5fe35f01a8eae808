"""GLSL sources: finding shaders/, resolving #include, injecting #define flags.

shaders/ lives at the top of the checkout. The wheel ships the same files as the package
data folder polarbump_gl/_shaders (see pyproject.toml); the checkout wins when both exist.
`#include "method"` in a host shader stands for the method's own GLSL (its record's chunk, in
its folder under polarbump_gl/methods/), found by the record's METHOD_* define among the
program's defines; the host defines VERTEX_STAGE or FRAGMENT_STAGE before it, and the method's
file holds one hook per stage under those guards. `#include "shading"` likewise stands for the
shading model's GLSL (polarbump_gl/shading/<name>/), found by its SHADING_* define.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

from polarbump_gl.methods.registry import method_chunk
from polarbump_gl.resources import data_dir
from polarbump_gl.shading.registry import shading_chunk

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.M)
METHOD_INCLUDE = "method"  # the include name a host uses for the method's hooks
SHADING_INCLUDE = "shading"  # ... and for the shading model's


def shader_dir() -> Path:
    return data_dir("shaders", "scene.frag")


@cache
def _read(path: Path) -> str:
    return path.read_text()


def _expand(name: str, seen: tuple[str, ...], method: Path | None, model: Path | None = None) -> str:
    if name in seen:
        raise ValueError(f"#include cycle: {' -> '.join(seen + (name,))}")
    if name == SHADING_INCLUDE:
        if model is None:
            raise ValueError(f'{seen[0] if seen else name}: #include "shading" needs a SHADING_* define')
        text = _read(model)
    elif name == METHOD_INCLUDE:
        if method is None:
            raise ValueError(f'{seen[0] if seen else name}: #include "method" needs a METHOD_* define')
        text = _read(method)
    else:
        text = _read(shader_dir() / name)
    return _INCLUDE.sub(lambda m: _expand(m.group(1), seen + (name,), method, model), text)


def expand_includes(text: str, defines: tuple[str, ...] = (), origin: str = "<text>") -> str:
    """`text` with its includes expanded (`#include "method"`: the method named by `defines`)."""
    method, model = method_chunk(defines), shading_chunk(defines)
    return _INCLUDE.sub(lambda m: _expand(m.group(1), (origin,), method, model), text)


def source(name: str, defines: tuple[str, ...] = ()) -> str:
    """The shader `name` with includes expanded and `#define D` lines after #version."""
    text = _expand(name, (), method_chunk(defines), shading_chunk(defines))
    first, _, rest = text.partition("\n")
    if not first.startswith("#version"):
        raise ValueError(f"{name}: first line must be #version")
    flags = "".join(f"#define {d}\n" for d in defines)
    return f"{first}\n{flags}{rest}"
