"""A Scene builds MikkTSpace tangents and the vertex split only for a method that reads them
(Method.reads_tangents, Scene.for_method): the others draw the mesh as given, and
their frames equal those on the split mesh, whose split copies hold the same values."""

import numpy as np
import pytest

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene import tangent_split
from polarbump_gl.scene.scene import Scene

from .mikk_meshes import mirror_line

pytestmark = pytest.mark.gl

SIZE = (96, 72)
# the methods whose vertex attributes are computed from tangents_for (methods/attributes.py)
READERS = {"tbn", "polar-twist", "tbn-world", "tbn-vertex", "polar-world", "polar-world-lean"}


def test_reads_tangents_follows_the_vertex_attributes():
    assert {m.name for m in METHODS.values() if m.reads_tangents} == READERS


@pytest.fixture
def generator_calls(monkeypatch):
    calls: list[int] = []
    real = tangent_split.corner_tangents

    def counted(*args):
        calls.append(len(args[3]))  # the faces it was asked for (the 4 x 2 cell plane: 16)
        return real(*args)

    monkeypatch.setattr(tangent_split, "corner_tangents", counted)
    return calls


def test_a_method_without_tangents_builds_none_and_draws_the_same_frame(renderer, generator_calls):
    material = builtin_scene("default").material  # a normal map, so every method reads its uv
    scene = Scene(mirror_line(), material)
    free = [m for m in METHODS.values() if not m.reads_tangents]
    frames = {
        m.name: (renderer.render(scene, m, SIZE, "bilinear"), reference.render(renderer, scene, m, SIZE)) for m in free
    }
    assert generator_calls == []  # MikkTSpace never ran
    assert "tangents" not in scene.given_mesh.__dict__.get("_derived", {})

    # the same methods on the split mesh (15 vertices + 3 on the mirror line), as before
    split = Scene(mirror_line(), material).mesh
    assert len(split.positions) == 18 and generator_calls == [16]
    on_split = Scene(split, material)
    for m in free:
        gl, ref = frames[m.name]
        # bit-equal: the split copies hold the same position, normal and uv, faces in order
        assert np.array_equal(gl.color, renderer.render(on_split, m, SIZE, "bilinear").color), m.name
        assert np.array_equal(ref.color, reference.render(renderer, on_split, m, SIZE).color), m.name
        assert gl.mask.sum() > 1000, m.name  # the plane covers the frame's middle


def test_a_method_reading_tangents_builds_them_once(renderer, generator_calls):
    scene = Scene(mirror_line(), builtin_scene("default").material)
    renderer.render(scene, "flat", SIZE)
    assert generator_calls == []
    renderer.render(scene, "tbn", SIZE)
    reference.render(renderer, scene, "tbn-vertex", SIZE)
    assert generator_calls == [16]  # once per mesh: the reference reuses the renderer's
    assert len(scene.mesh.positions) == 18


def test_the_render_command_with_flat_builds_no_tangents(capsys, tmp_path, generator_calls):
    """The whole command, as on the 1M OBJ of docs/jobs.md: an OBJ with vt and vn drawn with flat."""
    from polarbump_gl.lab.scaling.cases import write_obj

    from .cli_run import run_cli

    m = mirror_line()
    obj = tmp_path / "mirror.obj"
    write_obj(obj, m.positions, m.normals, m.uvs, m.indices, True)
    code, _, err = run_cli(capsys, "--mesh", obj, "--method", "flat", "-o", tmp_path / "f.png", "--size", "64x48")
    assert code == 0 and generator_calls == [], err
    code, _, err = run_cli(capsys, "--mesh", obj, "--method", "flat,tbn", "-o", tmp_path / "t.png", "--size", "64x48")
    assert code == 0 and generator_calls == [16], err  # tbn reads them: built once, for its draw
