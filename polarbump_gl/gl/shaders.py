"""GLSL sources: finding shaders/, resolving #include, injecting #define flags.

shaders/ lives at the top of the checkout. The wheel ships the same files as the package
data folder polarbump_gl/_shaders (see pyproject.toml); the checkout wins when both exist.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

from polarbump_gl.resources import data_dir

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.M)


def shader_dir() -> Path:
    return data_dir("shaders", "scene.frag")


@cache
def _read(name: str) -> str:
    return (shader_dir() / name).read_text()


def _expand(name: str, seen: tuple[str, ...]) -> str:
    if name in seen:
        raise ValueError(f"#include cycle: {' -> '.join(seen + (name,))}")
    return _INCLUDE.sub(lambda m: _expand(m.group(1), seen + (name,)), _read(name))


def source(name: str, defines: tuple[str, ...] = ()) -> str:
    """The shader `name` with includes expanded and `#define D` lines after #version."""
    text = _expand(name, ())
    first, _, rest = text.partition("\n")
    if not first.startswith("#version"):
        raise ValueError(f"{name}: first line must be #version")
    flags = "".join(f"#define {d}\n" for d in defines)
    return f"{first}\n{flags}{rest}"
