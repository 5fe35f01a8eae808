"""One method, one record: every part a record declares exists in its folder
(polarbump_gl/methods/NAME/), and nothing outside the records names a method. A method whose
GLSL lacks a stage's hook, whose kernels, attributes, tags or committed bounds are missing,
fails here part by part."""

from __future__ import annotations

import itertools
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.gl import shaders
from polarbump_gl.gl.variant import method_defines, vertex_layout
from polarbump_gl.methods.attributes import ATTRIBUTES
from polarbump_gl.methods.record import TAGS, Kernels, Method
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene.material import Material

from . import regress

HOSTS = ("scene.vert", "scene.frag")  # method-blind: a flat list of includes and the shared lighting
_STAGE = re.compile(r"^#if defined\(VERTEX_STAGE\)\n(.*)^#elif defined\(FRAGMENT_STAGE\)\n(.*)^#endif\n", re.M | re.S)
SPACES, FRAMES = {"tangent-space", "world-space"}, {"uv-frame", "implied-frame"}


def _text(name: str) -> str:
    return (shaders.shader_dir() / name).read_text()


def stage_hooks(text: str) -> tuple[str, str] | None:
    """(vertex part, fragment part) of a method's GLSL, each with the unguarded text before them."""
    m = _STAGE.search(text)
    if m is None:
        return None
    common = text[: m.start()]
    return common + m.group(1), common + m.group(2)


def _declared(storage: str, text: str) -> set[str]:
    """Names declared `in` or `out` at the start of a line in GLSL text."""
    return set(re.findall(rf"^{storage} \w+ (\w+);", text, re.M))


def _glsl_problems(m: Method) -> list[str]:
    if not Path(m.chunk).is_file():
        return [f"{m.name}: its GLSL {m.chunk} does not exist"]
    hooks = stage_hooks(Path(m.chunk).read_text())
    if hooks is None:
        return [
            f"{m.name}: {Path(m.chunk).name} has no `#if defined(VERTEX_STAGE)` ... `#elif defined(FRAGMENT_STAGE)` hooks"
        ]
    vertex, fragment = hooks
    problems = []
    if "void method_vertex()" not in vertex:
        problems.append(f"{m.name}: its vertex hook defines no method_vertex()")
    if "tangent_space(Fragment f)" not in fragment:
        problems.append(f"{m.name}: its fragment hook defines no tangent_space(Fragment f)")
    k = m.kernels
    own = "void light_to_tangent(" in fragment
    common = '#include "chunks/light_to_tangent.glsl"' in fragment
    if m.shades_in_world:
        if "normal_to_world(" not in fragment:
            problems.append(f"{m.name}: SHADE_IN_WORLD but its fragment hook defines no normal_to_world()")
    elif own == common:
        problems.append(f"{m.name}: its fragment hook needs exactly one light_to_tangent (its own or the chunk's)")
    elif isinstance(k, Kernels) and (k.light_to_tangent is not None) != own:
        problems.append(f"{m.name}: a light_to_tangent kernel goes with its own light_to_tangent in the GLSL")
    for a in m.attributes:
        if a not in ATTRIBUTES:
            problems.append(f"{m.name}: attribute {a!r} is not in methods/attributes.py")
        elif ATTRIBUTES[a].glsl_name not in _declared("in", vertex):
            problems.append(f"{m.name}: its vertex hook declares no `in {ATTRIBUTES[a].glsl_name}`")
    missing_varyings = _declared("in", fragment) - _declared("out", vertex)
    if missing_varyings:
        problems.append(f"{m.name}: its vertex hook writes no {', '.join(sorted(missing_varyings))}")
    for name in re.findall(r'^\s*#include "([^"]+)"', vertex + fragment, re.M):
        if not name.startswith("chunks/") or not (shaders.shader_dir() / name).is_file():
            problems.append(f"{m.name}: includes {name}, not a shared chunk in shaders/chunks/")
    return problems


def record_problems(m: Method) -> list[str]:
    """Every missing or inconsistent part of one record, as sentences."""
    problems = _glsl_problems(m)
    k = m.kernels
    if not isinstance(k, Kernels) or not callable(k.tangent_space):
        problems.append(f"{m.name}: no float64 tangent_space kernel")
    elif m.shades_in_world:
        if k.normal_to_world is None or k.to_tangent is None:
            problems.append(f"{m.name}: SHADE_IN_WORLD needs normal_to_world and to_tangent kernels")
    elif (k.to_tangent is None) == (k.light_to_tangent is None):
        problems.append(f"{m.name}: exactly one of the to_tangent and light_to_tangent kernels is needed")
    unknown = m.tags - set(TAGS)
    if unknown:
        problems.append(f"{m.name}: unknown tag(s) {', '.join(sorted(unknown))} (methods/record.py TAGS)")
    if m.tags & SPACES != {"world-space" if m.shades_in_world else "tangent-space"}:
        problems.append(f"{m.name}: tags world-space/tangent-space disagree with SHADE_IN_WORLD")
    if "floor" not in m.tags and len(m.tags & FRAMES) != 1:
        problems.append(f"{m.name}: exactly one of the tags uv-frame, implied-frame (or floor)")
    text = Path(m.chunk).read_text() if Path(m.chunk).is_file() else ""
    all_glsl = (
        text
        + "".join(_text(f) for f in HOSTS)
        + "".join(p.read_text() for p in (shaders.shader_dir() / "chunks").glob("*.glsl"))
    )
    for flag in m.variant_flags + m.flags:
        if not re.search(rf"#if(?:n?def| defined\(| !defined\()\s*{flag}\b", all_glsl):
            problems.append(f"{m.name}: flag {flag} is tested nowhere in its GLSL or shaders/")
    bounds = regress.load_bounds()
    missing = [s for s in regress.SCENES if m.name not in bounds.get(s, {})]
    if missing:
        problems.append(
            f"{m.name}: no committed bounds on {', '.join(missing)} (python -m tests.make_goldens --methods {m.name})"
        )
    return problems


@pytest.mark.parametrize("name", list(METHODS))
def test_record_is_complete(name):
    assert record_problems(METHODS[name]) == []


def test_each_define_names_one_glsl_file():
    """gl/shaders.py finds a program's GLSL by its METHOD_* define: one file per define."""
    files: dict[str, set] = {}
    for m in METHODS.values():
        files.setdefault(m.define, set()).add(Path(m.chunk))
    assert {d: f for d, f in files.items() if len(f) != 1} == {}


def test_the_host_shaders_name_no_method():
    """Everything a method needs in either stage is its hooks; the hosts only call them."""
    names = "|".join(re.escape(n) for n in sorted(METHODS, key=len, reverse=True))
    for host in HOSTS:
        assert re.findall(r"METHOD_\w*", _text(host)) == [], host
        assert re.findall(rf"(?<![\w-])(?:{names})(?![\w-])", _text(host)) == [], host


def test_every_attribute_is_read_by_some_vertex_hook():
    read = set()
    for m in METHODS.values():
        hooks = stage_hooks(Path(m.chunk).read_text())
        read |= _declared("in", hooks[0]) if hooks else set()
    assert {a.glsl_name for a in ATTRIBUTES.values()} <= read


@pytest.mark.parametrize("name", list(METHODS))
def test_reads_tangent_attribute_is_what_the_vertex_hook_reads(name):
    """reads_tangent_attribute is whether the GLSL reads in_tangent."""
    m = METHODS[name]
    hooks = stage_hooks(Path(m.chunk).read_text())
    assert hooks is not None
    assert m.reads_tangent_attribute == ("in_tangent" in _declared("in", hooks[0]))


def test_the_check_catches_a_missing_part(tmp_path):
    """The checker is not vacuous: a record whose parts are absent is reported, part by part."""
    tbn = METHODS["tbn"]
    broken = replace(tbn, name="nope", define="METHOD_NOPE", chunk=tmp_path / "nope.glsl", attributes=("spin",))
    got = "\n".join(record_problems(broken))
    for part in ("nope.glsl does not exist", "no committed bounds"):
        assert part in got
    no_hooks = tmp_path / "nohooks.glsl"
    no_hooks.write_text("struct TangentSpace { vec3 n; };\n")
    assert any("VERTEX_STAGE" in p for p in record_problems(replace(tbn, chunk=no_hooks)))
    spin = replace(tbn, attributes=("spin",))
    assert any("'spin'" in p for p in record_problems(spin))
    no_kernel = replace(tbn, kernels=Kernels(tbn.kernels.tangent_space))
    assert any("exactly one of" in p for p in record_problems(no_kernel))
    no_input = replace(METHODS["polar"], attributes=("tangent",))  # polar's vertex hook reads no tangent
    assert any("declares no `in in_tangent`" in p for p in record_problems(no_input))
    world = replace(tbn, flags=("SHADE_IN_WORLD",))
    assert any("normal_to_world" in p for p in record_problems(world))
    assert any("world-space/tangent-space" in p for p in record_problems(world))
    assert any("unknown tag" in p for p in record_problems(replace(tbn, tags=tbn.tags | {"shiny"})))


def test_scene_flags_are_declared_variants():
    """A per-mesh flag the renderer can add is one the compile test below builds."""
    for m in METHODS.values():
        if m.scene_flags is None:
            continue
        for scene_name in regress.SCENES:
            assert set(m.scene_flags(regress.scene(scene_name))) <= set(m.variant_flags)


def test_polar_world_charts_follow_the_mesh():
    """One chart on a plane (every normal is +Z, 90 degrees from the chosen axis), two on a
    closed mesh, whose normals take every direction."""
    m = METHODS["polar-world"]
    assert m.scene_flags(builtin_scene("plane")) == ("POLAR_ONE_CHART",)
    assert m.scene_flags(builtin_scene("sphere-pole")) == ()


def _variants(m: Method):
    """Every define set the renderer can build for `m`, except those tests/test_render.py
    compiles already (single-sided, no per-mesh flag)."""
    flag_sets = [()] + [
        c for r in range(1, len(m.variant_flags) + 1) for c in itertools.combinations(m.variant_flags, r)
    ]
    for flags, base_map, write_light_t, double_sided in itertools.product(
        flag_sets, (False, True), (False, True), (False, True)
    ):
        if flags or double_sided:
            yield (
                flags,
                Material(
                    base_color_map=np.ones((1, 1, 3), np.float32) if base_map else None, double_sided=double_sided
                ),
                write_light_t,
            )


@pytest.mark.gl
@pytest.mark.parametrize("name", list(METHODS))
def test_every_other_variant_compiles_and_links(renderer, name):
    m = METHODS[name]
    for flags, material, write_light_t in _variants(m):
        prog = renderer.program(method_defines(m, material, write_light_t) + flags)
        assert {a for a in prog if a.startswith("in_")} == set(vertex_layout(m, material)[1])
