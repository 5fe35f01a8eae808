"""What a method's record holds (the `METHODS` of its folder's record.py): everything the method is.

A Method names its dispatch define and its GLSL file (both stage hooks, in its folder), its extra
per-vertex attributes (attributes.py), the uniforms and per-mesh flags it computes from the scene,
its float64 kernels (its folder's kernels.py) and the tags the lab selects methods by. The
renderer uploads exactly that and nothing more; the reference dispatches on the same record.
Adding a method: docs/adding_a_method.md. tests/test_method_records.py fails when a part is missing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from polarbump_gl.scene.scene import Scene

Uniforms = dict[str, Any]  # uniform name -> value (a number, a vector, an array, a TextureInput)

# The tags a record may carry; the lab selects methods by these, never by name.
TAGS: dict[str, str] = {
    "tangent-space": "L and H are taken into tangent space and lit there (eq. 1, eq. 5)",
    "world-space": "the map's normal is taken out to world space and lit there (SHADE_IN_WORLD)",
    "uv-frame": "the map is read in the UV tangent frame it was authored in (MikkTSpace, glTF, bakers)",
    "implied-frame": "the frame is implied by N alone (the paper's latitude/longitude frame), not the UV one",
    "floor": "a cost or lighting floor, wrong on purpose: never a candidate",
    "paper": "one of the paper's two equations as it writes them (eq. 1 TBN, eq. 5 polar)",
    "polar-family": "built on the paper's polar frame (eq. 5)",
    "tbn-family": "built on a T, B, N matrix",
    "vertex-lit": "L and H (or their angles) computed per vertex and interpolated",
    "table": "sine and cosine read from a table texture (the paper's proposed speed-up)",
    "mesh-axis": "the polar frame about a per-mesh axis away from every vertex normal (geometry/polar_frame.py)",
}


@dataclass(frozen=True)
class TextureInput:
    """A uniform value that is a texture: (H, W, C) float32, row 0 = top of the image."""

    array: np.ndarray
    filter: str = "bilinear"
    wrap: tuple[str, str] = ("repeat", "repeat")  # (u, v): "repeat" or "clamp" (GL_CLAMP_TO_EDGE)


@dataclass(frozen=True)
class Kernels:
    """A method's float64 mirror. tangent_space(surface, scene) -> ts, then either
    to_tangent(ts, v) -> v'' applied to L and H, or light_to_tangent(ts) -> (L'', H'') for a
    method that interpolates them; a SHADE_IN_WORLD method adds normal_to_world(ts, n_map)
    (its to_tangent then only gives the L'' output)."""

    tangent_space: Callable[..., Any]
    to_tangent: Callable[..., Any] | None = None
    light_to_tangent: Callable[..., Any] | None = None
    normal_to_world: Callable[..., Any] | None = None


@dataclass(frozen=True)
class Method:
    name: str
    define: str  # the METHOD_* flag that names the method's program (gl/shaders.py finds its GLSL by it)
    chunk: Path  # the method's GLSL in its folder: both stage hooks, guarded by VERTEX_STAGE / FRAGMENT_STAGE
    attributes: tuple[str, ...]  # extra vertex attributes beyond position, normal, uv
    summary: str
    kernels: Kernels = field(compare=False)
    tags: frozenset[str] = frozenset()  # from TAGS
    order: int = 1000  # place in method lists (CLI, tables, reports): lower first
    flags: tuple[str, ...] = ()  # further fixed defines (SHADE_IN_WORLD)
    uses_normal_map: bool = True
    uniforms: Callable[[Scene], Uniforms] | None = field(default=None, compare=False)  # scene -> values
    scene_flags: Callable[[Scene], tuple[str, ...]] | None = field(default=None, compare=False)  # scene -> defines
    variant_flags: tuple[str, ...] = ()  # every define scene_flags can give, so tests compile each

    @property
    def defines(self) -> tuple[str, ...]:
        return (self.define, *self.flags)

    @property
    def shades_in_world(self) -> bool:
        return "SHADE_IN_WORLD" in self.flags

    @property
    def reads_tangent_attribute(self) -> bool:
        """Whether the vertex hook reads the tangent itself (the `tangent` attribute, in_tangent):
        the lab's roles of the methods engines ship (lab/method_roles.py)."""
        return "tangent" in self.attributes

    @property
    def reads_tangents(self) -> bool:
        """Whether any attribute the method reads is built from the mesh's tangents (the tangent,
        or polar-twist's and polar-world's twists): only then does a Scene build MikkTSpace
        tangents and their vertex split for it (Scene.for_method)."""
        from polarbump_gl.methods.attributes import ATTRIBUTES  # attributes -> geometry: kept out of import time

        return any(ATTRIBUTES[name].reads_tangents for name in self.attributes)

    def has(self, *tags: str) -> bool:
        """Whether the record carries every one of `tags` (names from TAGS)."""
        unknown = set(tags) - set(TAGS)
        if unknown:
            raise ValueError(f"unknown method tag(s) {', '.join(sorted(unknown))}; known: {', '.join(TAGS)}")
        return set(tags) <= self.tags
