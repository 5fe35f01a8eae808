"""The record of polar-stable: eq. 5 without asin/atan2 (hard case 4)."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.polar_stable import kernels
from polarbump_gl.methods.record import Kernels, Method

GLSL = Path(__file__).with_name("polar_stable.glsl")
METHODS = (
    Method(
        "polar-stable",
        "METHOD_POLAR_STABLE",
        GLSL,
        (),
        "eq. 5 with sin/cos read off N (no asin/atan2): well-conditioned at |y| ~ 1 (hard case 4)",
        Kernels(kernels.polar_stable_space, kernels.polar_stable_space_to_tangent),
        tags=frozenset({"tangent-space", "implied-frame", "polar-family"}),
        order=30,
    ),
)
