"""The normal-mapping methods, one record each: everything a method is, in one place.

A Method names its dispatch define and the GLSL chunk that holds its maths (shaders/chunks/),
its extra per-vertex attributes (attributes.py), the uniforms and per-mesh flags it computes
from the scene, and its float64 reference kernels (mirror/shading.py). The renderer uploads
exactly that and nothing more; the reference dispatches on the same record. Adding a method:
docs/adding_a_method.md. tests/test_method_records.py fails when a record's part is missing.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.geometry import trig_table
from polarbump_gl.geometry.polar_frame import polar_axis
from polarbump_gl.methods.attributes import ATTRIBUTES
from polarbump_gl.mirror import polar_world_lean, shading, shading_world
from polarbump_gl.scene.scene import Scene

Uniforms = dict[str, Any]  # uniform name -> value (a number, a vector, an array, a TextureInput)


@dataclass(frozen=True)
class TextureInput:
    """A uniform value that is a texture: (H, W, C) float32, row 0 = top of the image."""

    array: np.ndarray
    filter: str = "bilinear"
    wrap: tuple[str, str] = ("repeat", "repeat")  # (u, v): "repeat" or "clamp" (GL_CLAMP_TO_EDGE)


@dataclass(frozen=True)
class Kernels:
    """A method's float64 mirror. tangent_space(surface, scene) -> ts, then either
    to_tangent(ts, v) -> v'' applied to L and H, or light_to_tangent(ts) -> (L'', H'') for a
    method that interpolates them; a SHADE_IN_WORLD method adds normal_to_world(ts, n_map)
    (its to_tangent then only gives the L'' output)."""

    tangent_space: Callable[..., Any]
    to_tangent: Callable[..., Any] | None = None
    light_to_tangent: Callable[..., Any] | None = None
    normal_to_world: Callable[..., Any] | None = None


@dataclass(frozen=True)
class Method:
    name: str
    define: str  # the METHOD_* flag the dispatch in chunks/tangent_space_pars.glsl branches on
    chunk: str  # shaders/chunks/ file with the method's own maths, included by that branch
    attributes: tuple[str, ...]  # extra vertex attributes beyond position, normal, uv
    summary: str
    kernels: Kernels = field(compare=False)
    flags: tuple[str, ...] = ()  # further fixed defines (SHADE_IN_WORLD)
    uses_normal_map: bool = True
    uniforms: Callable[[Scene], Uniforms] | None = field(default=None, compare=False)  # scene -> values
    scene_flags: Callable[[Scene], tuple[str, ...]] | None = field(default=None, compare=False)  # scene -> defines
    variant_flags: tuple[str, ...] = ()  # every define scene_flags can give, so tests compile each

    @property
    def defines(self) -> tuple[str, ...]:
        return (self.define, *self.flags)

    @property
    def shades_in_world(self) -> bool:
        return "SHADE_IN_WORLD" in self.flags


def reads_tangents(method: Method) -> bool:
    """The method reads the mesh's tangents, so its Scene builds them and the vertex split
    (Scene.for_method): derived from the vertex attributes its record declares."""
    return any(ATTRIBUTES[name].reads_tangents for name in method.attributes)


def _trig_table_uniform(size: int, filter: str) -> Callable[[Scene], Uniforms]:
    """polar-lut's table texture (trig_table.py); GL_LINEAR is TextureInput's "bilinear"."""
    value = TextureInput(trig_table.table(size), "nearest" if filter == "nearest" else "bilinear")
    return lambda scene: {"u_trig_table": value}


def _polar_rotation(scene: Scene, both: bool = False) -> Uniforms:
    ax = polar_axis(scene.mesh)
    return {"u_polar_rotation": ax.rotation, **({"u_polar_rotation2": ax.rotation2} if both else {})}


def _polar_axes(scene: Scene) -> Uniforms:
    ax = polar_axis(scene.mesh)
    frame = np.column_stack([ax.axis, ax.axis2, np.cross(ax.axis, ax.axis2)])  # A, A2, A3 as columns
    return {"u_polar_axis": ax.axis, "u_polar_axis2": ax.axis2, "u_polar_frame": frame}


def _polar_lean_axes(scene: Scene) -> Uniforms:
    values = _polar_axes(scene)
    return {**values, "u_polar_axis_delta": values["u_polar_axis2"] - values["u_polar_axis"]}


def _polar_world_flags(scene: Scene) -> tuple[str, ...]:
    return ("POLAR_ONE_CHART",) if shading_world.polar_world_one_chart(polar_axis(scene.mesh)) else ()


def _lut(n: int, f: str) -> Method:
    space, to_tangent = shading.polar_lut_space(n, f)
    return Method(
        trig_table.variant_name(n, f),
        "METHOD_POLAR_LUT",
        "polar_lut_pars.glsl",
        (),
        f"eq. 5 with sin/cos from a {n}-entry table, {f} filtering",
        Kernels(space, to_tangent),
        uniforms=_trig_table_uniform(n, f),
    )


_ALL = [
    Method(
        "tbn",
        "METHOD_TBN",
        "tbn_pars.glsl",
        ("tangent",),
        "classic TBN matrix, the paper's eq. 1 baseline (per-vertex tangents)",
        Kernels(shading.tbn_space, shading.tbn_to_tangent),
    ),
    Method(
        "polar",
        "METHOD_POLAR",
        "polar_pars.glsl",
        (),
        "the paper's eq. 5: polar angles with native trig, no tangent attribute",
        Kernels(shading.polar_space, shading.polar_space_to_tangent),
    ),
    Method(
        "polar-stable",
        "METHOD_POLAR_STABLE",
        "polar_stable_pars.glsl",
        (),
        "eq. 5 with sin/cos read off N (no asin/atan2): well-conditioned at |y| ~ 1 (hard case 4)",
        Kernels(shading.polar_stable_space, shading.polar_stable_space_to_tangent),
    ),
    Method(
        "polar-safe",
        "METHOD_POLAR_SAFE",
        "polar_safe_pars.glsl",
        (),
        "polar-stable about a per-mesh axis away from every vertex normal (uniform u_polar_rotation)",
        Kernels(shading.polar_safe_space, shading.polar_safe_space_to_tangent),
        uniforms=lambda scene: _polar_rotation(scene),
    ),
    Method(
        "polar-twist",
        "METHOD_POLAR_TWIST",
        "polar_twist_pars.glsl",
        ("twist", "handedness"),
        "polar frames (two charts) turned about N per vertex onto the UV frame, w included",
        Kernels(shading.polar_twist_space, shading.polar_twist_space_to_tangent),
        uniforms=lambda scene: _polar_rotation(scene, both=True),
    ),
    Method(
        "flat",
        "METHOD_FLAT",
        "tangent_space_pars.glsl",
        (),
        "floor for lighting: no normal map, the geometric normal",
        Kernels(shading.normal_space, shading.flat_to_tangent),
        uses_normal_map=False,
    ),
    Method(
        "fetch",
        "METHOD_FETCH",
        "tangent_space_pars.glsl",
        (),
        "floor for normal mapping: the map's normal used untransformed, "
        "only the horizon test geometric (wrong on purpose)",
        Kernels(shading.normal_space, shading.fetch_to_tangent),
    ),
    Method(
        "tbn-deriv",
        "METHOD_TBN_DERIV",
        "tbn_deriv_pars.glsl",
        (),
        "TBN from screen-space derivatives (Schueler 2013), no tangent attribute",
        Kernels(shading.cotangent_frame, shading.tbn_to_tangent),
    ),
    *(_lut(n, f) for n in trig_table.SIZES for f in trig_table.FILTERS),
    Method(
        "polar-vertex",
        "METHOD_POLAR_VERTEX",
        "polar_vertex_pars.glsl",
        (),
        "eq. 5 with the angles of N, L and H computed per vertex and interpolated",
        Kernels(shading.polar_vertex_space, light_to_tangent=shading.polar_vertex_light_to_tangent),
    ),
    Method(
        "tbn-world",
        "METHOD_TBN_WORLD",
        "tbn_world_pars.glsl",
        ("tangent",),
        "the map's normal out to world space, one mat3 product (three.js, Filament, glTF viewer)",
        Kernels(shading.tbn_space, shading.tbn_to_tangent, normal_to_world=shading_world.tbn_to_world),
        flags=("SHADE_IN_WORLD",),
    ),
    Method(
        "tbn-vertex",
        "METHOD_TBN_VERTEX",
        "tbn_vertex_pars.glsl",
        ("tangent",),
        "L and H into tangent space per vertex, interpolated, renormalised per fragment",
        Kernels(shading_world.tbn_vertex_space, light_to_tangent=shading_world.tbn_vertex_light_to_tangent),
    ),
    Method(
        "polar-world",
        "METHOD_POLAR_WORLD",
        "polar_world_pars.glsl",
        ("packed_twist",),
        "the map's normal out of the twisted polar frame (two floats per vertex; one chart where "
        "the mesh allows, else two)",
        Kernels(
            shading_world.polar_world_space,
            shading_world.polar_world_space_to_tangent,
            normal_to_world=shading_world.polar_world_space_to_world,
        ),
        flags=("SHADE_IN_WORLD",),
        uniforms=_polar_axes,
        scene_flags=_polar_world_flags,
        variant_flags=("POLAR_ONE_CHART",),
    ),
    Method(
        "polar-world-lean",
        "METHOD_POLAR_WORLD_LEAN",
        "polar_world_lean_pars.glsl",
        ("packed_twist",),
        "polar-world with its fragment maths folded for fewer GPU instructions (ACO: 0.90x tbn-world's "
        "busy cycles on RDNA, docs/benchmark.md)",
        Kernels(
            polar_world_lean.polar_world_lean_space,
            polar_world_lean.polar_world_lean_space_to_tangent,
            normal_to_world=polar_world_lean.polar_world_lean_space_to_world,
        ),
        flags=("SHADE_IN_WORLD",),
        uniforms=_polar_lean_axes,
        scene_flags=_polar_world_flags,
        variant_flags=("POLAR_ONE_CHART",),
    ),
]
METHODS: dict[str, Method] = {m.name: m for m in _ALL}


def get_method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        near = difflib.get_close_matches(name, [*METHODS, "all"], n=1)
        hint = f"did you mean {near[0]}? " if near else ""
        raise InputError("--method", f"unknown method {name!r}; {hint}choose from {', '.join(METHODS)}, all") from None


def parse_methods(spec: str) -> list[Method]:
    """'tbn', 'tbn,polar' or 'all'."""
    if spec == "all":
        return list(METHODS.values())
    names = [s.strip() for s in spec.split(",") if s.strip()]
    if not names:
        raise InputError("--method", "empty method list")
    return [get_method(n) for n in dict.fromkeys(names)]
