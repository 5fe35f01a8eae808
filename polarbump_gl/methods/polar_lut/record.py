"""The records of the polar-lut variants: eq. 5 with sin/cos from a table, one per table size
and filter (geometry/trig_table.py)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from polarbump_gl.geometry import trig_table
from polarbump_gl.methods.polar_lut import kernels
from polarbump_gl.methods.record import Kernels, Method, TextureInput, Uniforms
from polarbump_gl.scene.scene import Scene

GLSL = Path(__file__).with_name("polar_lut.glsl")


def _trig_table_uniform(size: int, filter: str) -> Callable[[Scene], Uniforms]:
    """The table texture; GL_LINEAR is TextureInput's "bilinear"."""
    value = TextureInput(trig_table.table(size), "nearest" if filter == "nearest" else "bilinear")
    return lambda scene: {"u_trig_table": value}


def _lut(n: int, f: str, order: int) -> Method:
    space, to_tangent = kernels.polar_lut_space(n, f)
    return Method(
        trig_table.variant_name(n, f),
        "METHOD_POLAR_LUT",
        GLSL,
        (),
        f"eq. 5 with sin/cos from a {n}-entry table, {f} filtering",
        Kernels(space, to_tangent),
        tags=frozenset({"tangent-space", "implied-frame", "polar-family", "table"}),
        order=order,
        uniforms=_trig_table_uniform(n, f),
    )


METHODS = tuple(
    _lut(n, f, 90) for n in trig_table.SIZES for f in trig_table.FILTERS
)  # one order: the variants keep the table's size-then-filter order among themselves
