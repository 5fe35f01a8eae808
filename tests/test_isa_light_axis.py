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
    return light_axis.measure_axis(("navi21",), methods, counts=(1, 2), models=light_axis.MODELS)


def _cyc(result, method, model, count):
    return light_axis.frag_cycles(result, "navi21", method, model, count)


@needs_radv
def test_more_lights_cost_more_and_tangent_space_pays_per_light(small):
    for model in light_axis.MODELS:
        for m in ("tbn", "tbn-world"):
            assert not light_axis.looped(small, "navi21", m, model, 2), (m, model)  # two lights unroll
            assert _cyc(small, m, model, 2) > _cyc(small, m, model, 1), (m, model)
        # tbn takes each light's L and H (and V, for pbr) into tangent space; tbn-world takes one
        # normal out: the second light costs tbn more busy cycles than it costs tbn-world
        tbn_step = _cyc(small, "tbn", model, 2) - _cyc(small, "tbn", model, 1)
        world_step = _cyc(small, "tbn-world", model, 2) - _cyc(small, "tbn-world", model, 1)
        assert tbn_step > world_step, model
    # pbr's BRDF (GGX, Smith, Schlick) is more work per light than Blinn-Phong's
    assert _cyc(small, "tbn", "pbr", 1) > _cyc(small, "tbn", "blinn-phong", 1)


@needs_radv
def test_one_directional_light_is_the_committed_one_light_variant(small):
    # the axis adds its own keys; its blinn-phong, one-light variant is the program docs/data/isa.json measured
    saved = json.loads(ISA_JSON.read_text())
    if saved["meta"]["mesa"] != small["meta"]["mesa"]:
        pytest.skip(f"docs/data/isa.json is Mesa {saved['meta']['mesa']}'s")
    for m in ("tbn", "tbn-world"):
        got = dict(small["families"]["navi21"][light_axis.key(m, "blinn-phong", 1)]["frag"])
        assert got.pop("loop") is False
        assert got == saved["families"]["navi21"][m]["frag"], m


def _fake(cycles: dict[tuple[str, int], tuple[int, bool]]) -> dict:
    rows = {
        light_axis.key(m, "pbr", c): {"frag": {"busy_cycles": cyc, "loop": loop}}
        for (m, c), (cyc, loop) in cycles.items()
    }
    return {"families": {"navi21": rows}}


def test_falls_behind_skips_counts_whose_loop_was_kept():
    # tbn ahead at 1 and 2 lights, "behind" at 4 only where its loop was kept (ACO's estimate then
    # ignores the trip count), truly behind at 8
    res = _fake(
        {
            ("tbn", 1): (90, False),
            ("tbn-world", 1): (100, False),
            ("tbn", 2): (190, False),
            ("tbn-world", 2): (200, False),
            ("tbn", 4): (900, True),
            ("tbn-world", 4): (400, False),
            ("tbn", 8): (900, False),
            ("tbn-world", 8): (800, False),
        }
    )
    assert light_axis.falls_behind(res, "navi21", "tbn", "pbr") == 8
    assert light_axis._ratios(res, "navi21", "tbn", "pbr") == "0.90, 0.95, n/a, 1.12"


@needs_radv
def test_committed_page_is_this_compilers(small):
    # docs/light_count.md's ACO tables come from light_axis.report: its tbn cells at 1 and 2 lights
    # (both unrolled) are what this compiler gives; rerun python -m polarbump_gl.lab.light_count --docs
    page = (ISA_JSON.parents[1] / "light_count.md").read_text()
    if f"Mesa {small['meta']['mesa']} RADV/ACO" not in page:
        pytest.skip("docs/light_count.md is another Mesa's")
    for model in light_axis.MODELS:
        table = page.split(f"### navi21, {model}\n", 1)[1].lstrip("\n").split("\n\n", 1)[0]
        row = next(line for line in table.splitlines() if line.startswith("| tbn | "))
        for c in (1, 2):
            r = _cyc(small, "tbn", model, c) / _cyc(small, "tbn-world", model, c)
            assert f"{_cyc(small, 'tbn', model, c)} ({r:.2f}x)" == row.split(" | ")[c].strip(), (model, c)
