"""Khronos' NormalTangentMirrorTest (assets/third_party/NormalTangentMirrorTest/SOURCE.md),
checked the way its author meant it to be by lab/mirror_model.py, the code behind
`render.py validate --mirror-model`: in every row the three normal-mapped cells shade like the
row's real sphere when the tangent frames are the ones the map was baked against."""

from __future__ import annotations

import pytest

from polarbump_gl.lab import mirror_model as mm
from polarbump_gl.methods.registry import METHODS, get_method
from polarbump_gl.scene.mesh import Mesh
from tests.cli_run import run_cli

pytestmark = pytest.mark.gl

# Methods that read the mesh's UV frame (a tangent or twist attribute, or UV derivatives); the
# others (the paper's eq. 5 family about a fixed axis, fetch, flat) do not, and so cannot match
# a map baked against MikkTSpace tangents.
UV_FRAME = ("tbn", "tbn-world", "tbn-vertex", "tbn-deriv", "polar-twist", "polar-world", "polar-world-lean")
NO_UV_FRAME = tuple(m for m in METHODS if m not in UV_FRAME)


def test_the_model_is_read_as_the_check_needs():
    mesh = mm.model_scene().mesh
    assert len(mm.geometry_cells(mesh)) == 10 and len(mm.mapped_cells(mesh)) == 30
    assert set(UV_FRAME) <= set(METHODS)  # every method is in one class or the other


@pytest.mark.parametrize("file_tangents", [True, False], ids=["file-tangents", "generated-tangents"])
@pytest.mark.parametrize("method", UV_FRAME)
def test_mapped_cells_shade_like_the_geometry(renderer, method, file_tangents):
    """Measured on llvmpipe: worst cell mean 1.24 levels, max 4.3, with the file's TANGENT and
    with ours alike. The pass marks (mirror_model.MEAN_PASS 2, MAX_PASS 8) allow for the
    low-poly cap, the 8-bit map and float32 differences between CPUs, while a wrong frame is
    25 to 45 levels off (below)."""
    (f,) = mm.measure(renderer, [get_method(method)], file_tangents=file_tangents)
    assert f.cells == 30
    assert f.passed, f


def test_a_wrong_handedness_fails_the_check(renderer):
    """The check is not vacuous: tangents whose w is forced to +1 (the mirrored cells' frames
    flipped) put tbn's worst cell 43.3 levels off."""
    scene = mm.model_scene()
    m = scene.mesh
    t = m.tangents.copy()
    t[:, 3] = 1.0
    broken = scene.with_(mesh=Mesh(m.positions, m.normals, m.uvs, m.indices, t, "w-plus-one"))
    assert mm.cell_errors(renderer, broken, "tbn")[:, 0].max() > 20.0


@pytest.mark.parametrize("method", NO_UV_FRAME)
def test_methods_without_the_uv_frame_are_visibly_off(renderer, method):
    """A finding, held: the paper's eq. 5 methods take their frame about a fixed axis, not the
    map's; on this model their worst cell is 44.0 to 44.7 levels off (fetch 44.0, flat 25.0)."""
    (f,) = mm.measure(renderer, [get_method(method)])
    assert f.worst_mean > 15.0 and not f.passed


def test_validate_prints_the_mirror_model_tables(capsys):
    code, out, err = run_cli(capsys, "validate", "--method", "tbn,polar", "--mirror-model")
    assert code == 0, err
    rows = [ln for ln in out.splitlines() if ln.startswith("| tbn |") or ln.startswith("| polar |")]
    # the islands table, then the model with the file's tangents and with generated ones
    assert len(rows) == 6
    assert [r.endswith("| yes |") for r in rows[2:]] == [True, False, True, False]


def test_a_file_that_is_not_the_model_is_one_line(capsys, tmp_path):
    from polarbump_gl.builtin.primitives import ASSETS_DIR

    code, _, err = run_cli(capsys, "validate", "--method", "tbn", "--mirror-model", ASSETS_DIR / "example.glb")
    assert code == 2 and "Traceback" not in err
    assert err.strip().endswith("is not laid out as NormalTangentMirrorTest (10 rows of a sphere and 3 mapped cells)")
    code, _, err = run_cli(capsys, "validate", "--mirror-model", tmp_path / "none.gltf")
    assert code == 2 and err.strip().endswith(
        "not found: give the path of NormalTangentMirrorTest.gltf (glTF-Sample-Models 2.0)"
    )
