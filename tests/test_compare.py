"""render.py compare: both error kinds for each method, a JSON with the same figures, heatmaps;

and supplied tangents really drive tbn."""

import json

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.cli.main import main as cli_main
from polarbump_gl.lab.speed_error.run import bench_errors
from polarbump_gl.metrics import error_stats, measure_methods, measure_pair, pixel_error, silhouette
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.mesh import Mesh

pytestmark = pytest.mark.gl


def test_compare_writes_figures_and_heatmaps(tmp_path, capsys):
    code = cli_main(["compare", "--scene", "sphere-pole", "--size", "96x96", "-o", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0
    data = json.loads((tmp_path / "compare.json").read_text())
    tbn, polar = data["methods"]["tbn"], data["methods"]["polar"]
    # implementation error is float32 against float64: well under 2/255 (see test_reference.py)
    assert tbn["implementation"]["all"]["max_levels"] < 2
    assert polar["implementation"]["interior"]["fraction_within_tolerance"] >= 0.999
    # the pole faces the camera: polar's frame is twisted, the method error is tens of levels
    assert polar["method"]["all"]["p99_9_levels"] > 50
    assert polar["method"]["light_t_max_angle_deg"] > 90
    assert tbn["method"]["light_t_max_angle_deg"] < 0.1  # float32 rounding of L'' only
    for kind in ("implementation", "method"):
        assert f"polar          {kind}" in out
        img = np.asarray(Image.open(tmp_path / f"sphere-pole_polar_{kind}.png"))
        assert img.shape[1] > 96  # the frame plus its colour bar
    assert "PSNR" in out


def test_silhouette_is_the_covered_rim():
    m = np.zeros((5, 5), bool)
    m[1:4, 1:4] = True
    s = silhouette(m)
    assert s.sum() == 8 and not s[2, 2]


def test_supplied_tangents_are_used(renderer):
    """Tangents turned 90 degrees about N must turn the lighting, in GL and reference alike."""
    sc = builtin_scene("tangents")
    t = sc.mesh.tangents
    turned = np.column_stack([np.cross(sc.mesh.normals, t[:, :3]), t[:, 3]])
    mesh = Mesh(sc.mesh.positions, sc.mesh.normals, sc.mesh.uvs, sc.mesh.indices, turned, "turned")
    sc2 = sc.with_(mesh=mesh)
    size = (120, 90)
    gl, gl2 = renderer.render(sc, "tbn", size, "bilinear"), renderer.render(sc2, "tbn", size, "bilinear")
    ref2 = reference.render(renderer, sc2, "tbn", size)
    assert np.abs(gl.color - gl2.color)[gl.mask].max() > 0.3  # bumps lit from a side 90 degrees away
    assert error_stats(gl2, ref2)["all"]["max_levels"] < 2  # and the reference agrees with GL


def test_the_measured_pair_is_one_comparison_for_every_tool(renderer):
    """compare, the hard cases, the bench and the regression tests read one pair: GL X against
    reference X and against reference tbn, with one statistics schema."""
    sc, size = builtin_scene("sphere-pole"), (96, 72)
    tbn, polar = measure_methods(renderer, sc, ["tbn", "polar"], size)
    # tbn's reference is reference tbn itself: one comparison, and it is float32 rounding only
    assert tbn.ref is tbn.ref_tbn and tbn.implementation == tbn.error
    assert tbn.error["all"]["max_levels"] < 2  # the regression tests' bound, 2/255
    assert polar.ref_tbn is tbn.ref_tbn  # one reference tbn frame shared over the methods
    alone = measure_pair(renderer, sc, "polar", size)
    assert alone.error == polar.error and alone.implementation == polar.implementation
    # the pole faces the camera: polar's twisted frame costs tens of levels (as compare reports)
    assert polar.error["all"]["p99_9_levels"] > 50
    # the bench's figures are the same numbers under its own keys
    st = measure_pair(renderer, sc, "polar", size, tolerance=1 / 255).error
    b = bench_errors(st)
    err = pixel_error(polar.gl, polar.ref_tbn)[polar.gl.mask] * 255
    assert b["max"] == st["all"]["max_levels"] == float(err.max())
    # the share of pixels over one level; 1e-9: the rounding of count / pixels x 100 only
    assert b["over1_pct"] == pytest.approx(100 * np.mean(err > 1.0), abs=1e-9)
    assert b["angle_max"] == st["light_t_max_angle_deg"] > 90
