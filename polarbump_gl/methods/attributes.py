"""Per-vertex attributes a method may ask for, beyond position, normal and uv.

Each entry: GLSL input name, moderngl format, and a function mesh -> (V, k) float64 array.
Results are cached by the renderer per mesh.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from polarbump_gl.geometry.polar_frame import polar_axis, twist_in_chart, vertex_handedness, vertex_twist
from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.scene.mesh import Mesh


@dataclass(frozen=True)
class Attribute:
    glsl_name: str
    fmt: str  # e.g. "4f"
    compute: Callable[[Mesh], np.ndarray]


MIRROR_SCALE = 3.0  # polar_world_pars.glsl: the length of the stored twist is w's code


def packed_twist(mesh: Mesh) -> np.ndarray:
    """(V, 2) polar-world's per-vertex data: (cos g, sin g) of the UV tangent's twist from the
    polar frame of chart A (polar_frame.twist_in_chart), of length 1 where w = +1 and
    MIRROR_SCALE where w = -1 (mirrored UV islands): the handedness costs no extra float."""
    tan = tangents_for(mesh)
    cs = twist_in_chart(mesh.normals, tan, polar_axis(mesh).rotation)
    return np.where(tan[:, 3:4] < 0.0, MIRROR_SCALE, 1.0) * cs


ATTRIBUTES: dict[str, Attribute] = {
    "tangent": Attribute("in_tangent", "4f", tangents_for),
    # polar-twist (polar_frame.py): the UV tangent's twist in two polar charts, and w
    "twist": Attribute("in_twist", "4f", vertex_twist),
    "handedness": Attribute("in_handedness", "1f", vertex_handedness),
    "packed_twist": Attribute("in_packed_twist", "2f", packed_twist),
}
BASE = (("in_position", "3f"), ("in_normal", "3f"))
UV = ("in_uv", "2f")  # only when a texture is read: flat without a base-colour map needs none


def layout(names: tuple[str, ...], with_uv: bool = True) -> tuple[str, tuple[str, ...]]:
    """moderngl buffer format and GLSL attribute names for the base plus `names`."""
    base = BASE + ((UV,) if with_uv else ())
    fmts = [f for _, f in base] + [ATTRIBUTES[n].fmt for n in names]
    glsl = [g for g, _ in base] + [ATTRIBUTES[n].glsl_name for n in names]
    return " ".join(fmts), tuple(glsl)


def vertex_data(mesh: Mesh, names: tuple[str, ...], with_uv: bool = True) -> np.ndarray:
    cols = [mesh.positions, mesh.normals] + ([mesh.uvs] if with_uv else [])
    cols += [ATTRIBUTES[n].compute(mesh) for n in names]
    return np.hstack(cols).astype(np.float32)
