"""Per-vertex attributes a method may ask for, beyond position, normal and uv.

Each entry: GLSL input name, moderngl format, and a function mesh -> (V, k) float64 array.
Results are cached by the renderer per mesh.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from polarbump_gl.geometry.polar_frame import MIRROR_SCALE, packed_twist, vertex_handedness, vertex_twist  # noqa: F401 (MIRROR_SCALE: the GLSL constant)
from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.scene.mesh import Mesh


@dataclass(frozen=True)
class Attribute:
    glsl_name: str
    fmt: str  # e.g. "4f"
    compute: Callable[[Mesh], np.ndarray]
    reads_tangents: bool  # compute() reads tangents_for(mesh): drawing it needs Scene's vertex split


ATTRIBUTES: dict[str, Attribute] = {
    "tangent": Attribute("in_tangent", "4f", tangents_for, True),
    # polar-twist (polar_frame.py): the UV tangent's twist in two polar charts, and w
    "twist": Attribute("in_twist", "4f", vertex_twist, True),
    "handedness": Attribute("in_handedness", "1f", vertex_handedness, True),
    "packed_twist": Attribute("in_packed_twist", "2f", packed_twist, True),
}
BASE = (("in_position", "3f"), ("in_normal", "3f"))
UV = ("in_uv", "2f")  # only when a texture is read: flat without a base-colour map needs none


def layout(names: tuple[str, ...], with_uv: bool = True) -> tuple[str, tuple[str, ...]]:
    """moderngl buffer format and GLSL attribute names for the base plus `names`."""
    base = BASE + ((UV,) if with_uv else ())
    fmts = [f for _, f in base] + [ATTRIBUTES[n].fmt for n in names]
    glsl = [g for g, _ in base] + [ATTRIBUTES[n].glsl_name for n in names]
    return " ".join(fmts), tuple(glsl)
