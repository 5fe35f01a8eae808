"""The record of polar-safe: polar-stable about a per-mesh axis."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.polar_safe import kernels
from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.shared_kernels import polar_rotation_uniforms

GLSL = Path(__file__).with_name("polar_safe.glsl")
METHODS = (
    Method(
        "polar-safe",
        "METHOD_POLAR_SAFE",
        GLSL,
        (),
        "polar-stable about a per-mesh axis away from every vertex normal (uniform u_polar_rotation)",
        Kernels(kernels.polar_safe_space, kernels.polar_safe_space_to_tangent),
        tags=frozenset({"tangent-space", "implied-frame", "polar-family", "mesh-axis"}),
        order=40,
        uniforms=polar_rotation_uniforms,
    ),
)
