"""The record of polar: the paper's eq. 5."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.polar import kernels
from polarbump_gl.methods.record import Kernels, Method

GLSL = Path(__file__).with_name("polar.glsl")
METHODS = (
    Method(
        "polar",
        "METHOD_POLAR",
        GLSL,
        (),
        "the paper's eq. 5: polar angles with native trig, no tangent attribute",
        Kernels(kernels.polar_space, kernels.polar_space_to_tangent),
        tags=frozenset({"tangent-space", "implied-frame", "paper", "polar-family"}),
        order=20,
    ),
)
