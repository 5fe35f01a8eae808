"""The normal-mapping methods: each is a set of #define flags plus what it needs uploaded.

A Method names its extra per-vertex attributes (see attributes.py) and may add uniforms
computed from the scene; the renderer uploads exactly that and nothing more.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.geometry import trig_table
from polarbump_gl.geometry.polar_frame import polar_axis


@dataclass(frozen=True)
class TextureInput:
    """A uniform value that is a texture: (H, W, C) float32, row 0 = top of the image."""

    array: np.ndarray
    filter: str = "bilinear"
    repeat: bool = True


@dataclass(frozen=True)
class Method:
    name: str
    defines: tuple[str, ...]
    attributes: tuple[str, ...]  # extra vertex attributes beyond position, normal, uv
    summary: str
    uses_normal_map: bool = True
    uniforms: Callable[[object], dict] | None = field(default=None, compare=False)  # scene -> values


def _trig_table_uniform(size: int, filter: str):
    """polar-lut's table texture (trig_table.py); GL_LINEAR is TextureInput's "bilinear"."""
    value = TextureInput(trig_table.table(size), "nearest" if filter == "nearest" else "bilinear", True)
    return lambda scene: {"u_trig_table": value}


_ALL = [
    Method(
        "tbn", ("METHOD_TBN",), ("tangent",), "classic TBN matrix, the paper's eq. 1 baseline (per-vertex tangents)"
    ),
    Method("polar", ("METHOD_POLAR",), (), "the paper's eq. 5: polar angles with native trig, no tangent attribute"),
    # -- hard-case variants (issue 4) go here --
    Method(
        "polar-stable",
        ("METHOD_POLAR_STABLE",),
        (),
        "eq. 5 with sin/cos read off N (no asin/atan2): well-conditioned at |y| ~ 1 (hard case 4)",
    ),
    Method(
        "polar-safe",
        ("METHOD_POLAR_SAFE",),
        (),
        "polar-stable about a per-mesh axis away from every vertex normal (uniform u_polar_rotation)",
        uniforms=lambda scene: _polar_rotation(scene),
    ),
    Method(
        "polar-twist",
        ("METHOD_POLAR_TWIST",),
        ("twist", "handedness"),
        "polar frames (two charts) turned about N per vertex onto the UV frame, w included",
        uniforms=lambda scene: _polar_rotation(scene, both=True),
    ),
    # -- benchmark variants (issue 5) go here --
    Method(
        "flat", ("METHOD_FLAT",), (), "floor for lighting: no normal map, the geometric normal", uses_normal_map=False
    ),
    Method(
        "fetch",
        ("METHOD_FETCH",),
        (),
        "floor for normal mapping: the map's normal used untransformed, "
        "only the horizon test geometric (wrong on purpose)",
    ),
    Method(
        "tbn-deriv",
        ("METHOD_TBN_DERIV",),
        (),
        "TBN from screen-space derivatives (Schueler 2013), no tangent attribute",
    ),
    *(
        Method(
            trig_table.variant_name(n, f),
            ("METHOD_POLAR_LUT",),
            (),
            f"eq. 5 with sin/cos from a {n}-entry table, {f} filtering",
            uniforms=_trig_table_uniform(n, f),
        )
        for n in trig_table.SIZES
        for f in trig_table.FILTERS
    ),
    Method(
        "polar-vertex",
        ("METHOD_POLAR_VERTEX",),
        (),
        "eq. 5 with the angles of N, L and H computed per vertex and interpolated",
    ),
]
METHODS: dict[str, Method] = {m.name: m for m in _ALL}


def _polar_rotation(scene, both: bool = False) -> dict:
    ax = polar_axis(scene.mesh)
    return {"u_polar_rotation": ax.rotation, **({"u_polar_rotation2": ax.rotation2} if both else {})}


def get_method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise InputError("--method", f"unknown method {name!r}; choose from {', '.join(METHODS)}") from None


def parse_methods(spec: str) -> list[Method]:
    """'tbn', 'tbn,polar' or 'all'."""
    if spec == "all":
        return list(METHODS.values())
    names = [s.strip() for s in spec.split(",") if s.strip()]
    if not names:
        raise InputError("--method", "empty method list")
    return [get_method(n) for n in dict.fromkeys(names)]
