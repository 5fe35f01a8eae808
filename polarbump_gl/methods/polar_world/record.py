"""The record of polar-world: the map's normal out of the twisted polar frame."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.polar_world import kernels
from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.shared_kernels import polar_axes_uniforms, polar_world_flags

GLSL = Path(__file__).with_name("polar_world.glsl")
METHODS = (
    Method(
        "polar-world",
        "METHOD_POLAR_WORLD",
        GLSL,
        ("packed_twist",),
        "the map's normal out of the twisted polar frame (two floats per vertex; one chart where "
        "the mesh allows, else two)",
        Kernels(
            kernels.polar_world_space,
            kernels.polar_world_space_to_tangent,
            normal_to_world=kernels.polar_world_space_to_world,
        ),
        tags=frozenset({"world-space", "uv-frame", "polar-family", "mesh-axis"}),
        order=130,
        flags=("SHADE_IN_WORLD",),
        uniforms=polar_axes_uniforms,
        scene_flags=polar_world_flags,
        variant_flags=("POLAR_ONE_CHART",),
    ),
)
