"""The GL renderer's shaders as Vulkan GLSL: the one place that says what differs.

Sources, defines and the vertex layout come from gl/shaders.py and gl/renderer.py unchanged.
Vulkan GLSL then needs three things: `#version 450` for `#version 330 core`; a location on every
stage input and output (GL links varyings by name, Vulkan by location: each varying name gets
one location in both stages, and each vertex input its place in the renderer's buffer layout);
and bindings for the uniforms, which glslangValidator's `-R --amb` gives (spirv.py).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from polarbump_gl.gl import shaders
from polarbump_gl.gl.variant import method_defines, vertex_layout
from polarbump_gl.methods.record import Method
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene.material import Material

VERSION = "#version 450"
LIGHT_LOOP = "for (int i = 0; i < LIGHT_COUNT; ++i)"  # shaders/scene.frag's loop over the lights
UNROLL_EXTENSION = "#extension GL_EXT_control_flow_attributes : require"  # for [[unroll]]
# an interface declaration on a line of its own: optional interpolation qualifier, in/out, type, name
_DECL = re.compile(r"^(\s*)((?:flat|smooth|noperspective)\s+)?(in|out)\s+(\w+)\s+(\w+)\s*;", re.M)


@dataclass(frozen=True)
class Variant:
    """One program the renderer can build for a method: its key in the tables ("polar-world" or
    "polar-world+POLAR_ONE_CHART"), the method, the per-mesh flags on top of the default, and
    the shading model (None: the renderer's default, blinn-phong; the light counts go in extra),
    and whether the light loop is marked [[unroll]] (a lab variant: the renderer's own build leaves
    unrolling to the compiler, which keeps the loop past a size)."""

    key: str
    method: Method
    extra: tuple[str, ...] = ()
    shading: str | None = None
    unroll: bool = False

    def defines(self, material: Material | None = None) -> tuple[str, ...]:
        """The renderer's defines for the timed frame (no L'' output); its default material:
        a normal map, no base-colour map, single-sided."""
        return method_defines(self.method, material or Material(), shading=self.shading) + self.extra


def variants(methods: list[Method] | None = None) -> list[Variant]:
    """Every method's default variant, then one per flag its scene_flags can add."""
    out = []
    for m in methods if methods is not None else list(METHODS.values()):
        out.append(Variant(m.name, m))
        out += [Variant(f"{m.name}+{flag}", m, (flag,)) for flag in m.variant_flags]
    return out


def _retarget(text: str, name: str) -> str:
    first, _, rest = text.partition("\n")
    if not first.startswith("#version"):
        raise ValueError(f"{name}: first line must be #version")
    return f"{VERSION}\n{rest}"


def _unrolled(text: str, name: str) -> str:
    """`text` with the light loop marked [[unroll]]: NIR then unrolls it whatever its size."""
    if text.count(LIGHT_LOOP) != 1:
        raise ValueError(f"{name}: expected one light loop `{LIGHT_LOOP}`")
    first, _, rest = text.partition("\n")
    return f"{first}\n{UNROLL_EXTENSION}\n" + rest.replace(LIGHT_LOOP, f"[[unroll]] {LIGHT_LOOP}")


def _located(text: str, locations: dict[str, int], stage: str) -> str:
    def put(m: re.Match) -> str:
        indent, interp, io, typ, name = m.groups()
        if name not in locations:
            raise ValueError(f"{stage}: {io} {name} has no location (not in the vertex layout or varyings)")
        return f"{indent}layout(location = {locations[name]}) {interp or ''}{io} {typ} {name};"

    return _DECL.sub(put, text)


def _stage_only(text: str, stage: str) -> str:
    """`text` without the other stage's hook of the method's GLSL (the `#if defined(VERTEX_STAGE)`
    ... `#elif defined(FRAGMENT_STAGE)` ... `#endif` block), so that its interface declarations
    are not taken for this stage's."""
    out, depth, skip_at = [], 0, None
    for line in text.splitlines(keepends=True):
        s = line.strip()
        if s.startswith("#if"):
            depth += 1
            if s == "#if defined(VERTEX_STAGE)" and stage != "VERTEX_STAGE":
                skip_at = depth
                out.append(line)
                continue
        elif s == "#elif defined(FRAGMENT_STAGE)" and depth == skip_at:
            skip_at = None
        elif s == "#elif defined(FRAGMENT_STAGE)" and stage != "FRAGMENT_STAGE":
            skip_at = depth
            out.append(line)
            continue
        elif s.startswith("#endif"):
            if depth == skip_at:
                skip_at = None
            depth -= 1
        if skip_at is None:
            out.append(line)
    return "".join(out)


def sources(variant: Variant, vert: str = "scene.vert", frag: str = "scene.frag") -> tuple[str, str, tuple]:
    """(vertex source, fragment source, vertex attributes ((location, components, offset), ...), stride)."""
    defines = tuple(sorted(set(variant.defines())))  # the renderer's program key sorts them too
    v_text = _stage_only(_retarget(shaders.source(vert, defines), vert), "VERTEX_STAGE")
    f_text = _stage_only(_retarget(shaders.source(frag, defines), frag), "FRAGMENT_STAGE")
    if variant.unroll:
        f_text = _unrolled(f_text, frag)
    fmt, names = vertex_layout(variant.method, Material())
    comps = [int(part[:-1]) for part in fmt.split()]
    attr_loc = {n: i for i, n in enumerate(names)}
    # inputs of branches this variant's defines leave out still need a location to parse
    idle = sorted({m.group(5) for m in _DECL.finditer(v_text) if m.group(3) == "in"} - attr_loc.keys())
    inputs = {**attr_loc, **{n: len(names) + i for i, n in enumerate(idle)}}
    varyings = sorted(
        {m.group(5) for m in _DECL.finditer(v_text) if m.group(3) == "out"}
        | {m.group(5) for m in _DECL.finditer(f_text) if m.group(3) == "in"}
    )
    vary_loc = {n: i for i, n in enumerate(varyings)}
    v_text = _located(v_text, {**inputs, **vary_loc}, vert)
    f_text = _located(f_text, vary_loc, frag)
    offsets = [sum(comps[:i]) * 4 for i in range(len(comps))]
    attrs = tuple((attr_loc[n], c, o) for n, c, o in zip(names, comps, offsets))
    return v_text, f_text, (attrs, sum(comps) * 4)
