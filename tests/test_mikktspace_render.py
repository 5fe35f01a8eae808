"""The sphere-pole frame drawn with generated tangents against the same frame drawn with the
reference MikkTSpace's tangents written into a GLB as TANGENT (formats/gltf/writer.py)."""

from __future__ import annotations

import numpy as np
import pytest

from polarbump_gl.builtin import scenes
from polarbump_gl.formats.gltf.writer import write_glb
from polarbump_gl.formats.loader import load_mesh_file
from polarbump_gl.metrics import displayable
from polarbump_gl.scene.mesh import Mesh
from tests.mikk_meshes import GOLDEN_DIR, MESHES

pytestmark = pytest.mark.gl


def test_sphere_pole_from_generated_tangents_equals_the_reference_tangents_in_a_file(renderer, tmp_path):
    scene = scenes.builtin_scene("sphere-pole")
    source = MESHES["builtin-sphere-pole"]()
    assert np.array_equal(scene.mesh.indices, source.indices)  # the sphere needs no split
    ref = np.load(GOLDEN_DIR / "builtin-sphere-pole.npz")["tangent"].astype(np.float64)
    per_vertex = np.zeros((len(source.positions), 4))
    per_vertex[source.indices.reshape(-1)] = ref  # one frame per vertex: the reference agrees
    assert np.array_equal(per_vertex[source.indices.reshape(-1)], ref)  # at all of a vertex's corners
    glb = write_glb(
        tmp_path / "pole.glb",
        [(Mesh(source.positions, source.normals, source.uvs, source.indices, per_vertex), 0)],
        [{}],
    )
    loaded = load_mesh_file(glb).mesh
    assert loaded.tangents is not None
    size = (256, 256)
    ours = renderer.render(scene, "tbn", size)
    theirs = renderer.render(scene.with_(mesh=loaded), "tbn", size)
    assert (ours.mask == theirs.mask).all()
    levels = np.abs(displayable(ours.color) - displayable(theirs.color))[ours.mask].max() * 255
    # the file holds float32 positions, normals, UVs and tangents; 1 level is the bound
    assert levels <= 1.0
