"""The record of polar-world-lean: polar-world folded for fewer GPU instructions."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.polar_world_lean import kernels
from polarbump_gl.methods.record import Kernels, Method, Uniforms
from polarbump_gl.methods.shared_kernels import polar_axes_uniforms, polar_world_flags
from polarbump_gl.scene.scene import Scene


def _lean_axes(scene: Scene) -> Uniforms:
    values = polar_axes_uniforms(scene)
    return {**values, "u_polar_axis_delta": values["u_polar_axis2"] - values["u_polar_axis"]}


GLSL = Path(__file__).with_name("polar_world_lean.glsl")
METHODS = (
    Method(
        "polar-world-lean",
        "METHOD_POLAR_WORLD_LEAN",
        GLSL,
        ("packed_twist",),
        "polar-world with its fragment maths folded for fewer GPU instructions (ACO: 0.90x tbn-world's "
        "busy cycles on RDNA, docs/benchmark.md)",
        Kernels(
            kernels.polar_world_lean_space,
            kernels.polar_world_lean_space_to_tangent,
            normal_to_world=kernels.polar_world_lean_space_to_world,
        ),
        tags=frozenset({"world-space", "uv-frame", "polar-family", "mesh-axis"}),
        order=140,
        flags=("SHADE_IN_WORLD",),
        uniforms=_lean_axes,
        scene_flags=polar_world_flags,
        variant_flags=("POLAR_ONE_CHART",),
    ),
)
