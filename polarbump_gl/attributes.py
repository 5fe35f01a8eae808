"""Per-vertex attributes a method may ask for, beyond position, normal and uv.

Each entry: GLSL input name, moderngl format, and a function mesh -> (V, k) float64 array.
Results are cached by the renderer per mesh.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .mesh import Mesh
from .tangents import tangents_for


@dataclass(frozen=True)
class Attribute:
    glsl_name: str
    fmt: str  # e.g. "4f"
    compute: Callable[[Mesh], np.ndarray]


ATTRIBUTES: dict[str, Attribute] = {
    "tangent": Attribute("in_tangent", "4f", tangents_for),
}
BASE = (("in_position", "3f"), ("in_normal", "3f"), ("in_uv", "2f"))


def layout(names: tuple[str, ...]) -> tuple[str, tuple[str, ...]]:
    """moderngl buffer format and GLSL attribute names for the base plus `names`."""
    fmts = [f for _, f in BASE] + [ATTRIBUTES[n].fmt for n in names]
    glsl = [g for g, _ in BASE] + [ATTRIBUTES[n].glsl_name for n in names]
    return " ".join(fmts), tuple(glsl)


def vertex_data(mesh: Mesh, names: tuple[str, ...]) -> np.ndarray:
    cols = [mesh.positions, mesh.normals, mesh.uvs] + [ATTRIBUTES[n].compute(mesh) for n in names]
    return np.hstack(cols).astype(np.float32)
