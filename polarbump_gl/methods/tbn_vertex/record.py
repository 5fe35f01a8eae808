"""The record of tbn-vertex: per-vertex tangent-space lighting."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.tbn_vertex import kernels

GLSL = Path(__file__).with_name("tbn_vertex.glsl")
METHODS = (
    Method(
        "tbn-vertex",
        "METHOD_TBN_VERTEX",
        GLSL,
        ("tangent",),
        "L and H into tangent space per vertex, interpolated, renormalised per fragment",
        Kernels(kernels.tbn_vertex_space, light_to_tangent=kernels.tbn_vertex_light_to_tangent),
        tags=frozenset({"tangent-space", "uv-frame", "tbn-family", "vertex-lit"}),
        order=120,
    ),
)
