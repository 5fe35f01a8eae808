"""The record of polar-vertex: eq. 5 on angles interpolated from the vertices."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.polar_vertex import kernels
from polarbump_gl.methods.record import Kernels, Method

GLSL = Path(__file__).with_name("polar_vertex.glsl")
METHODS = (
    Method(
        "polar-vertex",
        "METHOD_POLAR_VERTEX",
        GLSL,
        (),
        "eq. 5 with the angles of N, L and H computed per vertex and interpolated",
        Kernels(kernels.polar_vertex_space, light_to_tangent=kernels.polar_vertex_light_to_tangent),
        tags=frozenset({"tangent-space", "implied-frame", "polar-family", "vertex-lit"}),
        order=100,
    ),
)
