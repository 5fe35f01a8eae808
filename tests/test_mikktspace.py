"""Generated tangents against the reference MikkTSpace (mikktspace.c via pymikktspace), per
corner, on the goldens tests/make_mikk_goldens.py writes; and what Scene's vertex split gives
the renderer, the reference and the methods.

Tolerances: the reference computes in float32 from float32 inputs, we in float64; on these
meshes the two agree to 0.0015 degrees (the issue's bound is 0.01 degrees), and w exactly."""

from __future__ import annotations

import numpy as np
import pytest

from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.metrics import angular_error_deg
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.mikktspace import corner_tangents
from polarbump_gl.scene.scene import Scene
from tests.mikk_meshes import GOLDEN_DIR, MESHES, barrel, inputs_crc, mirror_test

MAX_DEG = 0.01  # the bound; float32 against float64 differ by <= 0.0015 degrees here
# corners where the reference has no frame (it returns its untouched default): only these
UNDEFINED = {"degenerate-uvs": 21, "non-manifold": 1}


def _golden(name: str, mesh: Mesh) -> np.ndarray:
    data = np.load(GOLDEN_DIR / f"{name}.npz")
    assert int(data["inputs_crc"]) == inputs_crc(mesh), f"{name}: golden is stale (python -m tests.make_mikk_goldens)"
    return data["tangent"].astype(np.float64)


def _no_frame(ref: np.ndarray) -> np.ndarray:
    """The reference's "no frame": its initial (1, 0, 0) left in place (with w = -1), or a
    zero sum normalised to (0, 0, 0)."""
    default = np.all(ref[:, :3] == (1.0, 0.0, 0.0), axis=1) & (ref[:, 3] == -1.0)
    return default | np.all(ref[:, :3] == 0.0, axis=1)


@pytest.mark.parametrize("name", list(MESHES))
def test_corner_tangents_equal_the_reference(name):
    mesh = MESHES[name]()
    ref = _golden(name, mesh)
    ct = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    t, w, defined = ct.tangent.reshape(-1, 3), ct.w.reshape(-1), ct.defined.reshape(-1)
    assert np.array_equal(w, ref[:, 3])  # handedness: exactly, undefined corners included
    assert int((~defined).sum()) == UNDEFINED.get(name, 0)
    assert _no_frame(ref[~defined]).all()  # we call undefined only what the reference left undefined
    assert angular_error_deg(t[defined], ref[defined, :3]).max() <= MAX_DEG
    # every frame is a unit tangent orthogonal to the unit normal (float64 rounding: 1e-9)
    n = mesh.normals[mesh.indices.reshape(-1)]
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    assert np.abs(np.linalg.norm(t, axis=1) - 1.0).max() < 1e-9
    assert np.abs(np.sum(t * n, axis=1)).max() < 1e-9


def _scene_corner_frames(mesh: Mesh) -> tuple[Mesh, np.ndarray]:
    """The mesh a Scene draws, and its per-vertex tangents read at every corner."""
    drawn = Scene(mesh).mesh
    return drawn, tangents_for(drawn)[drawn.indices.reshape(-1)]


def _scene_error(name: str) -> tuple[Mesh, np.ndarray, np.ndarray, np.ndarray]:
    mesh = MESHES[name]()
    ref = _golden(name, mesh)
    drawn, got = _scene_corner_frames(mesh)
    ok = ~_no_frame(ref)
    return drawn, got, ref, np.where(ok, angular_error_deg(got[:, :3], ref[:, :3]), 0.0)


@pytest.mark.parametrize("name", list(MESHES))
def test_the_drawn_mesh_carries_the_reference_frame_at_every_corner(name):
    drawn, got, ref, err = _scene_error(name)
    assert err.max() <= MAX_DEG
    assert np.array_equal(got[:, 3], ref[:, 3])
    assert len(drawn.indices) == len(MESHES[name]().indices)  # faces kept, in order


# -- the five defects of the previous tangents.py, each a regression test ------------------
def test_pole_vertices_a_whole_tile_apart_are_not_welded():
    """Defect 1: pole vertices whose u differ by whole tiles were welded; their tangents cancelled
    (224 of 256 pole corners more than 10 degrees off). Each pole corner keeps its own frame."""
    drawn, _, _, err = _scene_error("pole")
    pole = np.abs(drawn.normals[drawn.indices.reshape(-1), 1]) > 0.999
    assert pole.sum() == 2 * 32  # one corner per pole cell, both poles
    assert err[pole].max() <= MAX_DEG


def test_a_whole_tile_u_seam_keeps_each_sides_tangent():
    """Defect 2: across a u = 0 | 2 seam both sides were blended (1.4 to 7.5 degrees off)."""
    drawn, _, _, err = _scene_error("u-seam")
    seam = np.isin(drawn.uvs[drawn.indices.reshape(-1), 0], (0.0, 2.0))
    assert seam.sum() == 4 * 6  # four rows of cells, three corners on the seam per side each
    assert err[seam].max() <= MAX_DEG


def test_face_tangents_are_projected_and_normalised_before_the_angle_weighting():
    """Defect 3: the unprojected directions were summed and projected afterwards (2.8 degrees)."""
    _, _, _, err = _scene_error("warped-grid")
    assert err.max() <= MAX_DEG


def test_a_vertex_shared_by_two_mirrored_islands_is_split():
    """Defect 4: one tangent per vertex: half the mirror line's corners were 180 degrees off."""
    mesh = MESHES["mirror-line"]()
    drawn, got, ref, err = _scene_error("mirror-line")
    assert len(drawn.positions) == len(mesh.positions) + 3  # the three vertices on the line, once more
    assert err.max() <= MAX_DEG and np.array_equal(got[:, 3], ref[:, 3])
    line = drawn.positions[drawn.indices.reshape(-1), 0] == 0.0
    assert set(np.unique(got[line, 3])) == {-1.0, 1.0}


def test_coincident_corners_of_faces_without_a_shared_edge_are_not_welded():
    """Defect 5: a smooth cube with per-face UVs: corners equal in position, normal and UV on
    faces that share no edge were accumulated together (15 to 60 degrees off)."""
    drawn, _, _, err = _scene_error("smooth-cube")
    assert err.max() <= MAX_DEG
    assert len(drawn.positions) == 24  # already one vertex per face corner: nothing to split


def test_a_split_mesh_is_split_once_and_keeps_supplied_tangents_unsplit():
    mesh = MESHES["mirror-line"]()
    drawn = Scene(mesh).mesh
    assert Scene(drawn).mesh is drawn and Scene(mesh).mesh is drawn  # cached per mesh, idempotent
    with_t = Mesh(mesh.positions, mesh.normals, mesh.uvs, mesh.indices, np.tile([1.0, 0, 0, 1], (15, 1)))
    assert Scene(with_t).mesh is with_t


# A third-party file's own TANGENT (Blender's glTF exporter, which runs MikkTSpace) agrees
# with the reference to 0.0051 degrees on the Barrel and 0.0029 on the mirror test (float32
# baking), and so with ours; w exactly, including the mirror test's 120 mirrored corners.
FILE_TANGENTS = {"third-party-barrel": barrel, "third-party-mirror-test": mirror_test}


@pytest.mark.parametrize("name", list(FILE_TANGENTS))
def test_a_files_own_baked_tangents_are_the_reference_and_ours(name):
    mesh = FILE_TANGENTS[name](with_file_tangents=True)
    ref = _golden(name, mesh)
    baked = mesh.tangents[mesh.indices.reshape(-1)]
    ct = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    ours = ct.tangent.reshape(-1, 3)
    assert np.array_equal(baked[:, 3], ref[:, 3]) and np.array_equal(ct.w.reshape(-1), baked[:, 3])
    assert angular_error_deg(baked[:, :3], ref[:, :3]).max() <= MAX_DEG
    assert angular_error_deg(ours, baked[:, :3]).max() <= MAX_DEG


def _largest_turn_deg(mesh: Mesh) -> tuple[float, float]:
    """(largest angle between two corners' tangents within one triangle, the same over the
    triangles with a mirrored corner), as the drawn mesh carries them."""
    drawn = Scene(mesh).mesh
    c = tangents_for(drawn)[drawn.indices]
    d = c[:, :, :3] / np.linalg.norm(c[:, :, :3], axis=2, keepdims=True)
    turn = np.max(
        [np.degrees(np.arccos(np.clip(np.sum(d[:, a] * d[:, b], axis=1), -1, 1))) for a, b in ((0, 1), (1, 2), (0, 2))],
        axis=0,
    )
    mirrored = (c[:, :, 3] < 0).any(axis=1)
    return float(turn.max()), float(turn[mirrored].max()) if mirrored.any() else 0.0


@pytest.mark.parametrize("name", list(FILE_TANGENTS))
def test_the_real_assets_stay_inside_the_tangent_turn_limit(name):
    """Hard case tangent-turn: polar-world's packed handedness breaks where a mirrored
    triangle's tangents turn by more than 120 degrees. On the real assets the largest turn in
    a triangle is 90.4 degrees (Barrel, no mirrored triangle) and 36.5 (mirror test, whose 40
    mirrored triangles do not turn), with the file's tangents and with ours."""
    for file_tangents in (True, False):
        largest, mirrored = _largest_turn_deg(FILE_TANGENTS[name](with_file_tangents=file_tangents))
        assert largest < 91.0 and mirrored < 1.0, (largest, mirrored)
