"""The record of tbn-world: the engines' world-space TBN."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.shared_kernels import tbn_to_tangent
from polarbump_gl.methods.tbn_world import kernels

GLSL = Path(__file__).with_name("tbn_world.glsl")
METHODS = (
    Method(
        "tbn-world",
        "METHOD_TBN_WORLD",
        GLSL,
        ("tangent",),
        "the map's normal out to world space, one mat3 product (three.js, Filament, glTF viewer)",
        Kernels(kernels.tbn_world_space, tbn_to_tangent, normal_to_world=kernels.tbn_to_world),
        tags=frozenset({"world-space", "uv-frame", "tbn-family"}),
        order=110,
        flags=("SHADE_IN_WORLD",),
    ),
)
