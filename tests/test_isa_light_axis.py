"""lab/isa/light_axis.py: ACO busy cycles on the light-count axis (docs/light_count.md's ACO part)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from polarbump_gl.lab.isa import light_axis, spirv, vulkan
from polarbump_gl.methods.registry import METHODS

WHY = vulkan.missing() or spirv.missing()
needs_radv = pytest.mark.skipif(WHY is not None, reason=f"no null-device compile here: {WHY}")
ISA_JSON = Path(__file__).resolve().parents[1] / "docs" / "data" / "isa.json"


@pytest.fixture(scope="module")
def small():
    methods = [METHODS["tbn"], METHODS["tbn-world"]]
    return light_axis.measure_axis(("navi21",), methods, counts=light_axis.COUNTS, models=light_axis.MODELS)


def _cyc(result, method, model, count):
    return light_axis.frag_cycles(result, "navi21", method, model, count)


@needs_radv
def test_more_lights_cost_more_and_tangent_space_pays_per_light(small):
    for model in light_axis.MODELS:
        for m in ("tbn", "tbn-world"):
            cycles = [_cyc(small, m, model, c) for c in light_axis.COUNTS]
            assert cycles == sorted(set(cycles)), (m, model, cycles)  # strictly more with every count
        # tbn takes each light's L and H (and V, for pbr) into tangent space; tbn-world takes one
        # normal out: from 1 to 8 lights tbn's busy cycles grow more than tbn-world's
        tbn_step = _cyc(small, "tbn", model, 8) - _cyc(small, "tbn", model, 1)
        world_step = _cyc(small, "tbn-world", model, 8) - _cyc(small, "tbn-world", model, 1)
        assert tbn_step > world_step, model
    # pbr's BRDF (GGX, Smith, Schlick) is more work per light than Blinn-Phong's
    assert _cyc(small, "tbn", "pbr", 1) > _cyc(small, "tbn", "blinn-phong", 1)


@needs_radv
def test_unroll_changes_only_a_loop_the_compiler_kept(small):
    # [[unroll]] on a loop NIR unrolls anyway compiles to the same code: the figure is the build's
    rows = small["families"]["navi21"]
    kept = [k for k, r in rows.items() if r["frag"]["loop"]]
    for k, r in rows.items():
        if not r["frag"]["loop"]:
            assert r["frag"]["busy_cycles"] == r["frag"]["built_busy_cycles"], k
    assert light_axis.key("tbn", "pbr", 1) not in kept  # one light: a single pass, never a loop


@needs_radv
def test_one_directional_light_is_the_committed_one_light_variant(small):
    # the axis adds its own keys; its blinn-phong, one-light variant is the program docs/data/isa.json measured
    saved = json.loads(ISA_JSON.read_text())
    if saved["meta"]["mesa"] != small["meta"]["mesa"]:
        pytest.skip(f"docs/data/isa.json is Mesa {saved['meta']['mesa']}'s")
    for m in ("tbn", "tbn-world"):
        got = dict(small["families"]["navi21"][light_axis.key(m, "blinn-phong", 1)]["frag"])
        assert got.pop("loop") is False and got.pop("built_busy_cycles") == got["busy_cycles"]
        assert got == saved["families"]["navi21"][m]["frag"], m


@needs_radv
def test_committed_page_is_this_compilers(small):
    # docs/light_count.md's ACO tables come from light_axis.report: its tbn cells are what this
    # compiler gives; rerun python -m polarbump_gl.lab.light_count --docs
    page = (ISA_JSON.parents[1] / "light_count.md").read_text()
    if f"Mesa {small['meta']['mesa']} RADV/ACO" not in page:
        pytest.skip("docs/light_count.md is another Mesa's")
    for model in light_axis.MODELS:
        table = page.split(f"### navi21, {model}\n", 1)[1].lstrip("\n").split("\n\n", 1)[0]
        row = next(line for line in table.splitlines() if line.startswith("| tbn | "))
        for i, c in enumerate(light_axis.COUNTS, 1):
            r = _cyc(small, "tbn", model, c) / _cyc(small, "tbn-world", model, c)
            mark = " loop" if light_axis.looped(small, "navi21", "tbn", model, c) else ""
            assert f"{_cyc(small, 'tbn', model, c)}{mark} ({r:.2f}x)" == row.strip(" |").split(" | ")[i].strip(), (
                model,
                c,
            )
