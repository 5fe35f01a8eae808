"""The benchmark's quick mode: structure, finiteness, and the figures that do not depend on timing.

Timings are never asserted: they depend on the machine and its load. What is asserted is what
the bench computes deterministically: every variant is verified against its own float64
mirror, the floors are honestly far from the reference, and Mesa's op counts of the
variants are what their GLSL says.
"""

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest

from polarbump_gl.cli.main import main as cli_main
from polarbump_gl.geometry import trig_table
from polarbump_gl.lab.speed_error import analysis, nir, tables
from polarbump_gl.lab.speed_error import run as bench
from polarbump_gl.methods.registry import METHODS

pytestmark = pytest.mark.gl


@pytest.fixture(scope="module")
def quick(renderer):
    return bench.run_bench(bench.quick_config(), renderer, stream=io.StringIO())


def test_quick_covers_every_method_and_scene(quick):
    assert set(quick["scenes"]) == set(bench.QUICK_SCENES)
    assert set(quick["methods"]) == set(METHODS)  # new methods are measured without editing the bench
    for s in quick["scenes"].values():
        assert set(s["results"]) == set(METHODS)
        assert s["covered_pixels"] > 1000  # 320x240 frames in which the objects cover a fair area
        for r in s["results"].values():
            assert r["time"]["frames"] == 5
            assert r["time"]["min_ms"] <= r["time"]["median_ms"] <= r["time"]["max_ms"]
            assert set(r["method"]) == {"max", "p99", "mean", "over1_pct", "angle_max", "angle_p99"}


def test_every_figure_is_finite(quick):
    assert bench.check_finite(bench.to_json(quick)) == []


def test_every_variant_matches_its_own_reference(quick):
    """Implementation error: GL X against the float64 mirror of X. p99 under one 8-bit level
    (1/255) is the bench's "verified"; tbn's worst pixel is also under one level (float32
    against float64 shading, measured at about 0.2 levels)."""
    for sname, s in quick["scenes"].items():
        for name, r in s["results"].items():
            assert r["verified"], (sname, name, r["impl"], r["note"])
        assert s["results"]["tbn"]["impl"]["max"] < 1.0


def test_floors_are_honestly_far_from_the_reference(quick):
    """flat drops the bumps and fetch skips the transform: their method error against
    reference tbn is large (tens of levels at p99), while tbn-deriv, a correct frame from
    derivatives, stays within a few levels (per-face against per-vertex tangents)."""
    for s in quick["scenes"].values():
        res = s["results"]
        assert res["flat"]["method"]["p99"] > 20.0
        assert res["fetch"]["method"]["p99"] > 20.0
        assert res["tbn-deriv"]["method"]["p99"] < 5.0
        assert res["tbn"]["method"]["p99"] < 0.1  # tbn against itself: only float32 rounding


def test_bytes_per_vertex(quick):
    m = quick["methods"]
    assert m["tbn"]["bytes_per_vertex"] == 48  # position, normal, uv (32 B) + tangent xyzw (16 B)
    for name in ("polar", "tbn-deriv", "polar-vertex", trig_table.variant_name(1024, "linear")):
        assert m[name]["bytes_per_vertex"] == 32  # no tangent: the paper's point


def test_op_counts_follow_the_glsl(quick):
    m = quick["methods"]
    if m["tbn"]["ops"] is None:
        pytest.skip("this driver prints no NIR (MESA_GLSL=dump): no op counts")
    polar, tbn = m["polar"]["ops"]["fragment"], m["tbn"]["ops"]["fragment"]
    # angles of N, L and H: three asin and three atan2; sin/cos of alpha_N, and of alpha_v and d for L and H
    assert (polar["asin"], polar["atan"], polar["fsin_fcos"], polar["tex"]) == (3, 3, 10, 1)
    assert (tbn["asin"], tbn["atan"], tbn["fsin_fcos"], tbn["tex"]) == (0, 0, 0, 1)
    lut = m[trig_table.variant_name(256, "nearest")]["ops"]["fragment"]
    assert lut["fsin_fcos"] == 0 and lut["tex"] == 6  # the map + one RG look-up per sin/cos pair (5)
    vertex = m["polar-vertex"]["ops"]
    assert vertex["fragment"]["atan"] == 0 and vertex["fragment"]["asin"] == 0  # the angles moved ...
    assert vertex["vertex"]["atan"] == 3 and vertex["vertex"]["asin"] == 3  # ... to the vertex shader
    assert m["tbn-deriv"]["ops"]["fragment"]["fddx_fddy"] > 0


def test_outputs_written(quick, tmp_path):
    paths = tables.write_outputs(quick, tmp_path)
    data = json.loads(paths["json"].read_text())
    assert data["scenes"].keys() == quick["scenes"].keys()
    rows = list(csv.DictReader(open(paths["csv"])))
    assert len(rows) == len(bench.QUICK_SCENES) * len(METHODS)
    md = paths["md"].read_text()
    assert all(f"| {n} |" in md or f"| **{n}** |" in md for n in METHODS)


def test_pareto():
    pts = {"a": (1.0, 10.0), "b": (2.0, 1.0), "c": (3.0, 5.0), "d": (4.0, 0.5)}
    assert analysis.pareto(pts) == ["a", "b", "d"]  # c is slower and worse than b


def test_nir_count_parses_mesa_lines():
    text = "\n".join(
        [
            "\tvec1 32 ssa_1 = load_const (0x3f7ffea5 = 0.999979)",
            "\tvec1 32 ssa_2 = load_const (0xbcfe31af = -0.031030)",
            "\tvec1 32 ssa_3 = fmul ssa_0, ssa_1",
            "\tvec1 32 ssa_4 = fmul ssa_3, ssa_2",
            "\tvec1 32 ssa_5 = fadd ssa_4, ssa_3",
            "\tvec1 32 ssa_6 = fsin ssa_5",
            "\tvec3 32 ssa_7 = vec3 ssa_6, ssa_6, ssa_6",
            "\tvec4 32 ssa_8 = (float32)tex ssa_9 (coord), 0 (texture), 0 (sampler)",
            "\tvec1 32 ssa_10 = fddx ssa_5",
            "\tvec1 32 ssa_11 = b32csel ssa_1, ssa_2, ssa_3",
        ]
    )
    c = nir.count(text)
    assert (c["fmul"], c["fadd"], c["fsin_fcos"], c["tex"], c["fddx_fddy"], c["other"]) == (2, 1, 1, 1, 1, 1)
    assert c["alu"] == 6  # vec3 is a move, tex is not ALU
    assert (c["atan"], c["asin"]) == (1, 1)


def test_trig_table_matches_sin_cos():
    """Linear filtering between entries 4pi/N apart: error <= (4pi/N)^2 / 8 for sin and cos."""
    theta = np.linspace(-2 * np.pi, 2 * np.pi, 10001)[:-1]
    for n in trig_table.SIZES:
        got = trig_table.lookup(theta, n, "linear")
        bound = (4 * np.pi / n) ** 2 / 8 + 1e-6  # + float32 storage of the entries
        assert np.abs(got - np.stack([np.sin(theta), np.cos(theta)], -1)).max() < bound


def test_bad_scene_is_one_line_exit_2(capsys):
    assert cli_main(["bench", "--quick", "--scenes", "nope", "--out", "/tmp/never"]) == 2
    err = capsys.readouterr().err
    assert "unknown scene 'nope'" in err and "Traceback" not in err


def test_report_is_written_from_the_result(quick, tmp_path):
    from polarbump_gl.lab.speed_error import report as bench_report

    doc = tmp_path / "benchmark.md"
    bench_report.write(quick, doc, tmp_path / "img")
    text = doc.read_text()
    assert quick["meta"]["machine"]["gl_renderer"] in text  # the machine line
    assert all(f"Scene `{s}`" in text for s in bench.QUICK_SCENES)
    assert "## Conclusions" in text and "## What a GPU run would need to confirm" in text


def test_report_sentences_follow_the_figures():
    """The conclusions are chosen from the measurements, not written in advance."""
    from polarbump_gl.lab.speed_error import conclusions, sections

    def scene(flat, fetch, tbn):
        return {
            "covered_pixels": 1_000_000,
            "results": {k: {"time": {"median_ms": v}} for k, v in (("flat", flat), ("fetch", fetch), ("tbn", tbn))},
        }

    cheap_read = {"a": scene(10.0, 11.0, 20.0), "b": scene(10.0, 12.0, 30.0)}  # read 1-2 ns, transform 9-18
    assert "less than the whole TBN transform on every scene" in conclusions._map_read_vs_transform(cheap_read)
    assert "on the 2 scenes" in conclusions._map_read_vs_transform(cheap_read)
    dear_read = {"a": scene(10.0, 40.0, 45.0)}
    assert "more than the whole TBN transform on every scene" in conclusions._map_read_vs_transform(dear_read)
    costs = {"tex-nearest": 0.1, "tex-linear": 2.0, "fsin": 0.3, "fcos": 0.3}
    assert "A nearest table look-up costs less than native sin/cos" in sections._table_vs_trig({"opcost": costs})


def test_no_scene_named_is_one_line_exit_2(capsys):
    assert cli_main(["bench", "--quick", "--scenes", ",,", "--out", "/tmp/never"]) == 2
    err = capsys.readouterr().err.strip()
    assert (
        err
        == "render.py bench: error: --scenes: no scene named in ',,'; choose from default, sphere-pole, torus, dense"
    )


def test_from_json_refuses_a_result_missing_a_key(quick, tmp_path, capsys):
    broken = json.loads(json.dumps(tables.to_json(quick)))  # a deep copy: the fixture is shared
    del broken["meta"]["config"]
    src = tmp_path / "bench.json"
    src.write_text(json.dumps(broken))
    assert cli_main(["bench", "--from-json", str(src), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"render.py bench: error: {src}: meta.config: missing"
    assert not (tmp_path / "o").exists()  # refused before anything is written


def test_from_json_never_rewrites_its_own_input(quick, tmp_path, capsys):
    src = tmp_path / "bench.json"
    src.write_text(json.dumps(tables.to_json(quick), indent=1) + "\n")
    before = src.read_bytes()
    assert cli_main(["bench", "--from-json", str(src), "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == f"render.py bench: error: {src}: refusing to overwrite an input file"
    assert src.read_bytes() == before


class _Seen(dict):
    """A JSON object that notes the key path of every key read from it (and from what it holds)."""

    def __init__(self, data, path, log):
        super().__init__(data)
        self._path, self._log = path, log

    def _wrap(self, key, value):
        self._log.add(self._path + (key,))
        return _seen(value, self._path + (key,), self._log)

    def __getitem__(self, key):
        return self._wrap(key, super().__getitem__(key))

    def get(self, key, default=None):
        return self._wrap(key, super().__getitem__(key)) if key in self else default

    def items(self):
        return [(k, self._wrap(k, v)) for k, v in super().items()]

    def values(self):
        return [v for _, v in self.items()]


def _seen(value, path, log):
    if isinstance(value, dict):
        return _Seen(value, path, log)
    if isinstance(value, list):
        return [_seen(v, path + (i,), log) for i, v in enumerate(value)]
    return value


def test_every_key_the_readers_read_is_declared(quick, tmp_path, monkeypatch, capsys):
    """The schema of --from-json holds every key that the tables, the summary, the CSV and the
    --docs report read: the result is read through a recorder and each key path is looked up."""
    from polarbump_gl.cli import bench as bench_cli
    from polarbump_gl.formats.schema import declares
    from polarbump_gl.lab.speed_error import report as bench_report
    from polarbump_gl.lab.speed_error.result_schema import RESULT

    log: set = set()
    result = _seen(json.loads(json.dumps(tables.to_json(quick))), (), log)
    result["analysis"] = analysis.analyse(result)
    tables.markdown_tables(result), tables.csv_rows(result), bench_cli.summary(result)
    monkeypatch.chdir(tmp_path)
    bench_report.write(result, tmp_path / "benchmark.md", tmp_path / "img")
    # the light-count page's link is the generator's, and the committed page carries the same text
    link = f"## The light-count axis\n\n{bench_report.LIGHT_COUNT_SECTION}\n\n## GPU code"
    assert link in (tmp_path / "benchmark.md").read_text()
    assert link in (Path(__file__).resolve().parents[1] / "docs" / "benchmark.md").read_text()
    read = {p for p in log if p[0] != "analysis"}  # analysis is recomputed, never read from the file
    assert ("meta", "wall_s") in read and ("meta", "config", "size") in read  # the recorder saw the report
    missing = sorted({p[:1] + p[2:] if p[0] == "scenes" else p for p in read if not declares(RESULT, p)})
    assert missing == [], missing


def test_from_json_with_docs_refuses_a_result_without_wall_s(quick, tmp_path, monkeypatch, capsys):
    """Issue 20, kind 3: a result lacking meta.wall_s (read only by --docs) was a KeyError traceback."""
    broken = json.loads(json.dumps(tables.to_json(quick)))
    del broken["meta"]["wall_s"]
    src = tmp_path / "bench.json"
    src.write_text(json.dumps(broken))
    monkeypatch.chdir(tmp_path)
    assert cli_main(["bench", "--from-json", str(src), "--docs", "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.strip() == f"render.py bench: error: {src}: meta.wall_s: missing"
    assert not (tmp_path / "o").exists() and not (tmp_path / "docs").exists()  # refused before writing


def test_from_json_refuses_a_result_without_scenes(quick, tmp_path, monkeypatch, capsys):
    """The long fuzz run found it: `scenes: {}` reached the --docs conclusions, which read a first
    scene, and ended in a StopIteration traceback. The schema now asks for one scene at least."""
    broken = json.loads(json.dumps(tables.to_json(quick)))
    broken["scenes"] = {}
    src = tmp_path / "bench.json"
    src.write_text(json.dumps(broken))
    monkeypatch.chdir(tmp_path)
    assert cli_main(["bench", "--from-json", str(src), "--docs", "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.strip() == (
        f"render.py bench: error: {src}: scenes: expected at least 1 entry, got 0"
    )
    assert not (tmp_path / "o").exists() and not (tmp_path / "docs").exists()
