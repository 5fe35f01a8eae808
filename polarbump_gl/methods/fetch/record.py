"""The record of fetch: the floor for normal mapping."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.fetch import kernels
from polarbump_gl.methods.record import Kernels, Method

GLSL = Path(__file__).with_name("fetch.glsl")
METHODS = (
    Method(
        "fetch",
        "METHOD_FETCH",
        GLSL,
        (),
        "floor for normal mapping: the map's normal used untransformed, "
        "only the horizon test geometric (wrong on purpose)",
        Kernels(kernels.normal_space, kernels.fetch_to_tangent),
        tags=frozenset({"tangent-space", "floor"}),
        order=70,
    ),
)
