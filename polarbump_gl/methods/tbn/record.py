"""The record of tbn: the paper's eq. 1 baseline."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.shared_kernels import tbn_to_tangent
from polarbump_gl.methods.tbn import kernels

GLSL = Path(__file__).with_name("tbn.glsl")
METHODS = (
    Method(
        "tbn",
        "METHOD_TBN",
        GLSL,
        ("tangent",),
        "classic TBN matrix, the paper's eq. 1 baseline (per-vertex tangents)",
        Kernels(kernels.tbn_space, tbn_to_tangent),
        tags=frozenset({"tangent-space", "uv-frame", "paper", "tbn-family"}),
        order=10,
    ),
)
