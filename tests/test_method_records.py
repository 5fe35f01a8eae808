"""One method, one record: every part a record declares exists, and nothing outside the records
names a method. A method declared in methods/registry.py but missing its GLSL chunk, its branch
in the dispatch, its float64 kernels, its attributes or its committed bounds fails here."""

from __future__ import annotations

import itertools
import re
from dataclasses import replace

import numpy as np
import pytest

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.gl import shaders
from polarbump_gl.gl.variant import method_defines, vertex_layout
from polarbump_gl.methods.attributes import ATTRIBUTES
from polarbump_gl.methods.registry import METHODS, Kernels, Method
from polarbump_gl.scene.material import Material

from . import regress

DISPATCH = "chunks/tangent_space_pars.glsl"  # the fragment hooks
VERTEX_HOOKS = "chunks/method_vertex_pars.glsl"
HOSTS = ("scene.vert", "scene.frag")  # method-blind: a flat list of includes and the shared lighting
INLINE = "tangent_space_pars.glsl"  # a method whose few lines live in its dispatch branch
STAGE_FILES = (*HOSTS, VERTEX_HOOKS, DISPATCH)
_BRANCH = re.compile(r"^#(?:el)?if (defined\(METHOD_\w+\)(?: \|\| defined\(METHOD_\w+\))*)\s*$", re.M)


def _text(name: str) -> str:
    return (shaders.shader_dir() / name).read_text()


def hook_branches(name: str) -> dict[str, str]:
    """METHOD_* define -> the text of its #if/#elif branch in the dispatch file `name` (a branch
    shared by several defines, `#if defined(A) || defined(B)`, is each one's)."""
    text = _text(name)
    text = text[: text.rindex("#else\n")]  # the chain's last #else: no method's branch
    marks = list(_BRANCH.finditer(text))
    out = {}
    for i, m in enumerate(marks):
        body = text[m.end() : (marks[i + 1].start() if i + 1 < len(marks) else len(text))]
        for define in re.findall(r"METHOD_\w+", m.group(1)):
            out[define] = body
    return out


def dispatch_branches() -> dict[str, str]:
    return hook_branches(DISPATCH)


def _declared(storage: str, text: str) -> set[str]:
    """Names declared `in` or `out` at the start of a line in GLSL text."""
    return set(re.findall(rf"^{storage} \w+ (\w+);", text, re.M))


def record_problems(m: Method) -> list[str]:
    """Every missing or inconsistent part of one record, as sentences."""
    problems = []
    branches = dispatch_branches()
    branch = branches.get(m.define)
    if branch is None:
        problems.append(f"{m.name}: no `#elif defined({m.define})` branch in shaders/{DISPATCH}")
        branch = ""
    if not (shaders.shader_dir() / "chunks" / m.chunk).is_file():
        problems.append(f"{m.name}: its chunk shaders/chunks/{m.chunk} does not exist")
    elif m.chunk != INLINE and f'#include "chunks/{m.chunk}"' not in branch:
        problems.append(f"{m.name}: the {m.define} branch does not include chunks/{m.chunk}")
    k = m.kernels
    if not isinstance(k, Kernels) or not callable(k.tangent_space):
        problems.append(f"{m.name}: no float64 tangent_space kernel")
    elif m.shades_in_world:
        if k.normal_to_world is None or k.to_tangent is None:
            problems.append(f"{m.name}: SHADE_IN_WORLD needs normal_to_world and to_tangent kernels")
        if "normal_to_world(" not in branch:
            problems.append(f"{m.name}: SHADE_IN_WORLD but its branch defines no normal_to_world()")
    elif (k.to_tangent is None) == (k.light_to_tangent is None):
        problems.append(f"{m.name}: exactly one of the to_tangent and light_to_tangent kernels is needed")
    elif (k.light_to_tangent is not None) != ("#define OWN_LIGHT_TO_TANGENT" in branch):
        problems.append(f"{m.name}: a light_to_tangent kernel goes with OWN_LIGHT_TO_TANGENT in its branch")
    vertex_hook = hook_branches(VERTEX_HOOKS).get(m.define, "")
    for a in m.attributes:
        if a not in ATTRIBUTES:
            problems.append(f"{m.name}: attribute {a!r} is not in methods/attributes.py")
        elif ATTRIBUTES[a].glsl_name not in _declared("in", vertex_hook):
            problems.append(
                f"{m.name}: its vertex hook (shaders/{VERTEX_HOOKS}) declares no `in {ATTRIBUTES[a].glsl_name}`"
            )
    missing_varyings = _declared("in", branch) - _declared("out", vertex_hook)
    if missing_varyings:
        problems.append(f"{m.name}: its vertex hook writes no {', '.join(sorted(missing_varyings))}")
    all_glsl = "".join(_text(f) for f in STAGE_FILES) + "".join(
        p.read_text() for p in (shaders.shader_dir() / "chunks").glob("*.glsl")
    )
    for flag in m.variant_flags + m.flags:
        if not re.search(rf"#if(?:n?def| defined\(| !defined\()\s*{flag}\b", all_glsl):
            problems.append(f"{m.name}: flag {flag} is tested nowhere in shaders/")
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


def test_every_method_define_in_the_shaders_has_a_record():
    known = {m.define for m in METHODS.values()}
    named = {d for f in STAGE_FILES for d in re.findall(r"\bMETHOD_[A-Z0-9_]+\b", _text(f))}
    assert named - known == set()
    assert set(dispatch_branches()) == known  # one branch per define, no orphan branch
    assert set(hook_branches(VERTEX_HOOKS)) <= known


def test_the_host_shaders_name_no_method():
    """Everything a method needs in either stage is its hooks; the hosts only call them."""
    for host in HOSTS:
        assert re.findall(r"METHOD_\w*", _text(host)) == [], host


def test_every_attribute_a_vertex_hook_reads_is_declared():
    glsl_names = {a.glsl_name for a in ATTRIBUTES.values()}
    assert _declared("in", _text(VERTEX_HOOKS)) == glsl_names


def test_the_check_catches_a_missing_part():
    """The checker is not vacuous: a record whose parts are absent is reported, part by part."""
    tbn = METHODS["tbn"]
    broken = replace(tbn, name="nope", define="METHOD_NOPE", chunk="nope_pars.glsl", attributes=("spin",))
    got = "\n".join(record_problems(broken))
    for part in ("no `#elif defined(METHOD_NOPE)`", "nope_pars.glsl does not exist", "'spin'", "no committed bounds"):
        assert part in got
    no_kernel = replace(tbn, kernels=Kernels(tbn.kernels.tangent_space))
    assert any("exactly one of" in p for p in record_problems(no_kernel))
    no_input = replace(METHODS["polar"], attributes=("tangent",))  # polar's vertex hook reads no tangent
    assert any("declares no `in in_tangent`" in p for p in record_problems(no_input))
    world = replace(tbn, flags=("SHADE_IN_WORLD",))
    assert any("normal_to_world" in p for p in record_problems(world))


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
