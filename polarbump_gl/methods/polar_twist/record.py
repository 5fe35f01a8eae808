"""The record of polar-twist: polar frames turned onto the UV frame per vertex."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.polar_twist import kernels
from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.shared_kernels import polar_rotation_uniforms

GLSL = Path(__file__).with_name("polar_twist.glsl")
METHODS = (
    Method(
        "polar-twist",
        "METHOD_POLAR_TWIST",
        GLSL,
        ("twist", "handedness"),
        "polar frames (two charts) turned about N per vertex onto the UV frame, w included",
        Kernels(kernels.polar_twist_space, kernels.polar_twist_space_to_tangent),
        tags=frozenset({"tangent-space", "uv-frame", "polar-family", "mesh-axis"}),
        order=50,
        uniforms=lambda scene: polar_rotation_uniforms(scene, both=True),
    ),
)
