"""render.py isa: every method variant compiled by Mesa's RADV/ACO for five AMD families on a
null device, with figures that are deterministic and follow the work a shader does."""

from __future__ import annotations

import ctypes
import json
from pathlib import Path

import pytest

from polarbump_gl.cli.main import main
from polarbump_gl.lab.isa import glsl_vulkan, measure, spirv, vulkan
from polarbump_gl.lab.isa import vk_structs as V
from polarbump_gl.methods.registry import METHODS

WHY = vulkan.missing() or spirv.missing()
needs_radv = pytest.mark.skipif(WHY is not None, reason=f"no null-device compile here: {WHY}")
ISA_JSON = Path(__file__).resolve().parents[1] / "docs" / "data" / "isa.json"


@pytest.fixture(scope="module")
def compiled():
    return {c.variant.key: c for c in measure.compile_all(glsl_vulkan.variants())}


@pytest.fixture(scope="module")
def figures(compiled):
    out = {}
    for fam in vulkan.FAMILIES:
        dev = vulkan.NullDevice(fam)
        try:
            out[fam] = {k: measure.run_pipeline(dev, c) for k, c in compiled.items()}
        finally:
            dev.close()
    return out


def test_struct_layouts_match_vulkan_core_h():
    # sizes on x86-64 from vulkan_core.h (padding included): a field out of place changes them
    assert ctypes.sizeof(V.GraphicsPipelineCreateInfo) == 144
    assert ctypes.sizeof(V.ExecutableStatistic) == 544
    assert ctypes.sizeof(V.ExecutableProperties) == 536
    assert ctypes.sizeof(V.InternalRepresentation) == 552
    assert ctypes.sizeof(V.DepthStencilState) == 104
    assert ctypes.sizeof(V.RasterizationState) == 64


@needs_radv
def test_every_variant_compiles_for_every_family(figures):
    keys = [v.key for v in glsl_vulkan.variants()]
    assert len(keys) == len(METHODS) + sum(len(m.variant_flags) for m in METHODS.values())
    for fam, rows in figures.items():
        assert list(rows) == keys, fam
        for key, r in rows.items():
            for stage in ("vert", "frag"):
                f = r[stage]
                assert f["instructions"] > 0 and f["busy_cycles"] > 0 and f["code_size"] > 0, (fam, key, stage)
                assert f["spilled_vgprs"] == f["spilled_sgprs"] == 0, (fam, key, stage)
                assert f["subgroup_size"] in (32, 64), (fam, key, stage)


@needs_radv
def test_families_differ_where_the_hardware_does(figures):
    # GCN (vega10, polaris10) issues a wave64 over four cycles on a SIMD16, RDNA in one on a SIMD32
    # pair: the same fragment shader costs GCN more than twice the busy cycles of RDNA2
    for key in ("tbn", "tbn-world", "polar-world"):
        rdna2, gcn5 = figures["navi21"][key]["frag"]["busy_cycles"], figures["vega10"][key]["frag"]["busy_cycles"]
        assert gcn5 > 2 * rdna2, key


@needs_radv
def test_varyings_link_by_name(compiled):
    # Vulkan links stages by location: each fragment input sits where the vertex shader writes that name
    for key, c in compiled.items():
        outs, ins = c.reflection["vert"]["outputs"], c.reflection["frag"]["inputs"]
        assert ins, key
        for name, loc in ins.items():
            assert outs.get(name) == loc, (key, name)


@needs_radv
def test_vertex_inputs_follow_the_renderers_layout(compiled):
    c = compiled["tbn-world"]  # position 3f, normal 3f, uv 2f, tangent 4f, interleaved
    assert c.vertex.stride == 48
    assert c.vertex.attributes == ((0, 3, 0), (1, 3, 12), (2, 2, 24), (3, 4, 32))
    assert c.reflection["vert"]["inputs"] == {"in_position": 0, "in_normal": 1, "in_uv": 2, "in_tangent": 3}


@needs_radv
def test_figures_are_deterministic(figures):
    again = measure.measure(("navi21", "polaris10"), [glsl_vulkan.Variant(k, METHODS[k]) for k in ("tbn", "polar")])
    for fam, rows in again["families"].items():
        for key, r in rows.items():
            assert r == figures[fam][key], (fam, key)


@needs_radv
def test_more_work_reports_more_busy_cycles(figures):
    # the same variant plus the L'' output (a second render target and the transform into tangent
    # space): strictly more fragment work, so strictly more busy cycles on every family
    keys = ("tbn-world", "polar-world")
    more = measure.measure(
        vulkan.FAMILIES, [glsl_vulkan.Variant(k, METHODS[k], ("WRITE_TANGENT_LIGHT",)) for k in keys]
    )
    for fam in vulkan.FAMILIES:
        for key in keys:
            base, extra = figures[fam][key]["frag"], more["families"][fam][key]["frag"]
            assert extra["busy_cycles"] > base["busy_cycles"], (fam, key)
            assert extra["instructions"] > base["instructions"], (fam, key)


@needs_radv
def test_committed_json_is_this_compilers(figures):
    # docs/data/isa.json is `render.py isa --json` from this code: regenerate it after a shader edit
    saved = json.loads(ISA_JSON.read_text())
    dev = vulkan.NullDevice("navi21")
    mesa = dev.driver_version
    dev.close()
    if saved["meta"]["mesa"] != mesa:
        pytest.skip(f"docs/data/isa.json is Mesa {saved['meta']['mesa']}'s; another Mesa compiles differently")
    for fam, rows in figures.items():
        assert rows == saved["families"][fam], f"{fam}: rerun python render.py isa --json {ISA_JSON.name}"


@needs_radv
def test_cli_table_and_dump(capsys):
    assert main(["isa", "--family", "navi21", "--method", "tbn-world", "--stage", "frag"]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("tbn-world"))
    busy = measure.measure(("navi21",), [glsl_vulkan.Variant("tbn-world", METHODS["tbn-world"])])
    assert row.split()[2] == str(busy["families"]["navi21"]["tbn-world"]["frag"]["busy_cycles"])
    assert main(["isa", "--family", "navi21", "--dump-isa", "tbn-world"]) == 0
    assert "s_endpgm" in capsys.readouterr().out  # ACO's disassembly ends every program so


def test_cli_refuses_unknown_family(capsys):
    assert main(["isa", "--family", "navi22"]) == 2
    err = capsys.readouterr().err.strip()
    assert (
        err
        == "render.py isa: error: --family: unknown family 'navi22'; choose from gfx1100, navi21, navi10, vega10, polaris10"
    )


def _bench(p99: dict[str, float]) -> dict:
    """A bench result's shape with one scene: method error p99 per method, 2 ms each, 1000 pixels, 10 vertices."""
    res = {m: {"time": {"median_ms": 2.0}, "method": {"p99": e}} for m, e in p99.items()}
    return {
        "meta": {"config": {"size": [64, 48]}},
        "methods": {m: {"bytes_per_vertex": 40} for m in p99},
        "scenes": {"s": {"covered_pixels": 1000, "vertices": 10, "triangles": 4, "results": res}},
    }


def test_report_regenerates_from_the_committed_json():
    from polarbump_gl.lab.isa import report, table

    isa = json.loads(ISA_JSON.read_text())
    nav = isa["families"]["navi21"]
    errors = {m: 0.5 for m in report.methods_of(isa)} | {"polar": 50.0, "flat": 90.0, "fetch": 90.0}
    text = report.section(isa, _bench(errors), {"s": {}}, None)
    # the ISA-only table is what docs/benchmark.md shows: the page was rendered from this file
    frag = table.markdown_table(isa, "frag")
    assert frag in text
    assert frag in (ISA_JSON.parents[1] / "benchmark.md").read_text()
    # per fragment = busy cycles per wave / wave size, to two decimals, beside the llvmpipe figures
    tw = nav["tbn-world"]
    row = next(line for line in text.splitlines() if line.startswith("| tbn-world | 40 | 2.00 | 0.50 |"))
    assert f"{tw['frag']['busy_cycles'] / tw['frag']['subgroup_size']:.2f} / " in row
    # the frame estimate: 1000 fragments x cycles per fragment + 10 vertices x cycles per vertex, in millions
    est = 1000 * tw["frag"]["busy_cycles"] / 64 + 10 * tw["vert"]["busy_cycles"] / tw["vert"]["subgroup_size"]
    line = next(line for line in text.splitlines() if line.startswith("| s | 1,000 | 10 | tbn-world |"))
    assert line.split("|")[6].strip() == f"{est / 1e6:.2f}"  # column 6: navi21


def test_pareto_front_keeps_only_undominated_points():
    from polarbump_gl.lab.isa.report import pareto

    pts = {"cheap-wrong": (50.0, 100), "mid": (0.5, 200), "dominated": (0.6, 250), "exact-dear": (0.0, 300)}
    assert pareto(pts) == ["cheap-wrong", "mid", "exact-dear"]


@pytest.mark.parametrize(
    "argv, line",
    [
        (["--section-from", "b.json", "--family", "navi21"], "--family: does not apply with --section-from"),
        (["--dump-isa", "tbn", "--json", "i.json"], "--json: does not apply with --dump-isa"),
        (["--doc", "d.md"], "--doc: only with --section-from"),
    ],
)
def test_an_option_its_mode_ignores_is_refused(argv, line, capsys):
    assert main(["isa", *argv]) == 2
    assert capsys.readouterr().err.startswith(f"render.py isa: error: {line}")
