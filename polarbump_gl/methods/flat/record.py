"""The record of flat: the floor for lighting."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.flat import kernels
from polarbump_gl.methods.record import Kernels, Method

GLSL = Path(__file__).with_name("flat.glsl")
METHODS = (
    Method(
        "flat",
        "METHOD_FLAT",
        GLSL,
        (),
        "floor for lighting: no normal map, the geometric normal",
        Kernels(kernels.normal_space, kernels.flat_to_tangent),
        tags=frozenset({"tangent-space", "floor"}),
        order=60,
        uses_normal_map=False,
    ),
)
