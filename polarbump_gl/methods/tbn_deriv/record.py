"""The record of tbn-deriv: TBN from screen-space derivatives."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.shared_kernels import tbn_to_tangent
from polarbump_gl.methods.tbn_deriv import kernels

GLSL = Path(__file__).with_name("tbn_deriv.glsl")
METHODS = (
    Method(
        "tbn-deriv",
        "METHOD_TBN_DERIV",
        GLSL,
        (),
        "TBN from screen-space derivatives (Schueler 2013), no tangent attribute",
        Kernels(kernels.cotangent_frame, tbn_to_tangent),
        tags=frozenset({"tangent-space", "uv-frame", "tbn-family"}),
        order=80,
    ),
)
