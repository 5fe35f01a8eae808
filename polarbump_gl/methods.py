"""The normal-mapping methods: each is a set of #define flags plus what it needs uploaded.

A Method names its extra per-vertex attributes (see attributes.py) and may add uniforms
computed from the scene; the renderer uploads exactly that and nothing more.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .errors import InputError


@dataclass(frozen=True)
class TextureInput:
    """A uniform value that is a texture: (H, W, C) float32, row 0 = top of the image."""

    array: np.ndarray
    filter: str = "bilinear"
    repeat: bool = True


@dataclass(frozen=True)
class Method:
    name: str
    defines: tuple[str, ...]
    attributes: tuple[str, ...]  # extra vertex attributes beyond position, normal, uv
    summary: str
    uses_normal_map: bool = True
    uniforms: Callable[[object], dict] | None = field(default=None, compare=False)  # scene -> values

    @property
    def needs_tangent(self) -> bool:
        return "tangent" in self.attributes


_ALL = [
    Method("tbn", ("METHOD_TBN",), ("tangent",),
           "classic TBN matrix, the paper's eq. 1 baseline (per-vertex tangents)"),
    Method("polar", ("METHOD_POLAR",), (),
           "the paper's eq. 5: polar angles with native trig, no tangent attribute"),
    # -- hard-case variants (issue 4) go here --
    # -- benchmark variants (issue 5) go here --
]
METHODS: dict[str, Method] = {m.name: m for m in _ALL}


def get_method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise InputError("--method", f"unknown method {name!r}; choose from {', '.join(METHODS)}") from None


def parse_methods(spec: str) -> list[Method]:
    """'tbn', 'tbn,polar' or 'all'."""
    if spec == "all":
        return list(METHODS.values())
    names = [s.strip() for s in spec.split(",") if s.strip()]
    if not names:
        raise InputError("--method", "empty method list")
    return [get_method(n) for n in dict.fromkeys(names)]
