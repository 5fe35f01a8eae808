"""Output paths, option values, batch items and bump maps: what -o means, negative X,Y,Z,
refused non-finite frames, the batch's item rules, and what an ambiguous map_Bump is taken for."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.primitives import plane
from polarbump_gl.errors import InputError
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.maps.height import height_to_normal
from polarbump_gl.formats.obj.writer import write_obj
from polarbump_gl.formats.output.frame import save_frame
from polarbump_gl.gl import context
from polarbump_gl.gl.renderer import Frame, Renderer
from tests.cli_run import run_cli
from tests.test_inputs import no_temporaries, one_line

pytestmark = pytest.mark.gl
ROOT = Path(__file__).resolve().parent.parent
TORUS = ["--scene", "torus", "--method", "tbn", "--size", "64x48"]


def npy_frame(path):
    f = np.load(path)
    return f, ~np.isnan(f[..., 0])


# -- -o: a folder, `.`, a name without a suffix ----------------------------------------------------
def test_output_naming_an_existing_folder_writes_into_it(capsys, tmp_path):
    (tmp_path / "shots").mkdir()
    code, out, _ = run_cli(capsys, *TORUS, "-o", tmp_path / "shots", "--save-float", tmp_path / "shots")
    assert code == 0 and f"-> {tmp_path / 'shots' / 'torus_tbn.png'}" in out
    f, covered = npy_frame(tmp_path / "shots" / "torus_tbn.npy")
    assert covered.sum() > 200 and np.isfinite(f[covered]).all()  # the torus covers ~930 of 3072 pixels


def test_output_dot_and_trailing_slash(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert run_cli(capsys, *TORUS, "-o", ".")[0] == 0
    assert Image.open(tmp_path / "torus_tbn.png").size == (64, 48)
    assert run_cli(capsys, *TORUS, "-o", "new/")[0] == 0  # a folder that does not exist yet
    assert Image.open(tmp_path / "new" / "torus_tbn.png").size == (64, 48)


def test_output_without_a_suffix_gets_one(capsys, tmp_path):
    code, _, _ = run_cli(capsys, *TORUS, "-o", tmp_path / "frame", "--save-float", tmp_path / "err" / "frame")
    assert code == 0
    assert Image.open(tmp_path / "frame.png").size == (64, 48)
    assert np.load(tmp_path / "err" / "frame.npy").shape == (48, 64, 3)
    no_temporaries(tmp_path)


def test_output_through_a_file_and_empty(capsys, tmp_path):
    (tmp_path / "f.png").write_bytes(b"x")
    code, _, err = run_cli(capsys, *TORUS, "-o", tmp_path / "f.png" / "x.png")
    one_line(code, err, "f.png is a file, not a folder")
    code, _, err = run_cli(capsys, *TORUS, "-o", "")
    one_line(code, err, "-o", "expected a file or folder name, got ''")
    assert (tmp_path / "f.png").read_bytes() == b"x"


def test_temporary_looking_output_name(capsys, tmp_path):
    code, _, _ = run_cli(capsys, *TORUS, "-o", tmp_path / ".x.png.tmp.png")
    assert code == 0 and [p.name for p in tmp_path.iterdir()] == [".x.png.tmp.png"]


def test_output_over_an_unused_mtl_texture_is_refused(capsys, tmp_path):
    write_obj(tmp_path / "m.obj", [plane(2.0, 2)], "m.mtl", "mat")
    (tmp_path / "m.mtl").write_text("newmtl mat\nnorm tex.png\n")
    Image.fromarray(np.full((2, 2, 3), (128, 128, 255), np.uint8)).save(tmp_path / "tex.png")
    Image.fromarray(np.full((2, 2, 3), (128, 128, 255), np.uint8)).save(tmp_path / "other.png")
    before = (tmp_path / "tex.png").read_bytes()
    code, _, err = run_cli(
        capsys,
        *("--mesh", tmp_path / "m.obj", "--method", "tbn", "--normal-map", tmp_path / "other.png"),
        *("-o", tmp_path / "tex.png"),
    )
    one_line(code, err, "tex.png", "refusing to overwrite an input file")
    assert (tmp_path / "tex.png").read_bytes() == before


# -- numbers ------------------------------------------------------------------------------------------
def test_negative_numbers_in_xyz_options(capsys, tmp_path):
    code, _, err = run_cli(capsys, *TORUS, "--eye", "-2,1,3", "--light-dir", "-1,1,1", "--save-float", tmp_path / "a")
    assert code == 0, err
    code, _, _ = run_cli(capsys, *TORUS, "--eye=-2,1,3", "--light-dir=-1,1,1", "--save-float", tmp_path / "b")
    assert code == 0
    # the same camera and light either way: the same float32 frame
    np.testing.assert_array_equal(np.load(tmp_path / "a.npy"), np.load(tmp_path / "b.npy"))


@pytest.mark.parametrize("option", ["--ks", "--ambient", "--light-intensity"])
def test_values_beyond_float32_are_refused(capsys, tmp_path, option):
    code, _, err = run_cli(capsys, *TORUS, option, "1e39", "-o", tmp_path / "x.png")
    one_line(code, err, option, "float32")
    assert list(tmp_path.iterdir()) == []


def test_a_non_finite_frame_is_never_written(tmp_path):
    mask = np.ones((2, 2), bool)
    color = np.full((2, 2, 3), 0.5, np.float32)
    color[1, 1, 0] = np.inf
    with pytest.raises(InputError, match="1 of 4 covered pixels came out NaN or Inf"):
        save_frame(Frame(color, mask, None, 0.0), tmp_path / "f.png", tmp_path / "f.npy")
    assert list(tmp_path.iterdir()) == []


def test_products_that_overflow_float32_fail_the_run(capsys, tmp_path):
    code, _, err = run_cli(capsys, *TORUS, "--ks", "3e38", "--light-intensity", "1e6", "-o", tmp_path / "x.png")
    one_line(code, err, "covered pixels came out NaN or Inf", "nothing written")
    assert list(tmp_path.iterdir()) == []


def test_gltf_base_color_factor_nan_is_refused(tmp_path):
    from tests.test_inputs import gltf_with

    def change(doc):
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = ["NAN", 1, 1, 1]

    p = gltf_with(tmp_path, change)
    p.write_text(p.read_text().replace('"NAN"', "NaN"))
    with pytest.raises(InputError, match="NaN is not a JSON number"):
        scene_from_file(p)


def test_a_huge_height_map_strength_still_gives_unit_normals():
    h = np.zeros((4, 4))
    h[:, 2] = 1.0
    n = height_to_normal(h, 1e200)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-12)  # float64 rounding
    assert abs(n[0, 1, 0]) == pytest.approx(1.0)  # the step is a wall: the normal lies along x
    out = subprocess.run(
        [sys.executable, "-m", "polarbump_gl", "heightmap", "h.png", "n.png", "--strength", "1e200"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "--strength" in out.stderr


# -- batch ---------------------------------------------------------------------------------------------
def _batch(capsys, tmp_path, items):
    (tmp_path / "b.json").write_text(json.dumps(items))
    return run_cli(capsys, "batch", tmp_path / "b.json", "--out", tmp_path / "o")


def test_batch_item_asking_for_help(capsys, tmp_path):
    code, out, err = _batch(capsys, tmp_path, [{"scene": "torus", "help": True}])
    assert code == 1 and "usage" not in out
    assert 'failed: item 1 (torus): options: "help" is not a render option an item can set' in err


def test_batch_negative_xyz_as_list_and_as_text(capsys, tmp_path):
    items = [
        {"scene": "torus", "method": "tbn", "size": "64x48", "eye": [-2, 1, 3], "light-dir": [-1, 1, 1], "name": "a"},
        {"scene": "torus", "method": "tbn", "size": "64x48", "eye": "-2,1,3", "light-dir": "-1,1,1", "name": "b"},
        {"scene": "torus", "method": "tbn", "size": "64x48", "save-float": "c.npy", "output": "sub/"},
    ]
    code, _, err = _batch(capsys, tmp_path, items)
    assert code == 0, err
    a = np.asarray(Image.open(tmp_path / "o" / "a_tbn.png"))
    np.testing.assert_array_equal(a, np.asarray(Image.open(tmp_path / "o" / "b_tbn.png")))
    assert Image.open(tmp_path / "o" / "sub" / "torus_tbn.png").size == (64, 48)


def test_batch_os_errors_are_one_line_reasons(capsys, tmp_path):
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "blocker").write_text("x")
    code, _, err = _batch(capsys, tmp_path, [{"scene": "torus", "size": "64x48", "output": "blocker/f.png"}])
    assert code == 1 and "Errno" not in err
    assert "blocker/f_tbn.png: cannot write: a file stands where a folder of this path should be" in err


def test_batch_workers_exit_quietly_when_the_parent_is_killed(tmp_path):
    items = [{"scene": "torus", "method": "tbn", "size": "64x48", "turntable": 400, "name": f"t{k}"} for k in range(2)]
    (tmp_path / "b.json").write_text(json.dumps(items))
    cmd = [sys.executable, "render.py", "batch", str(tmp_path / "b.json"), "--out", str(tmp_path / "o"), "-j", "2"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.time() + 60
    while not any((tmp_path / "o").glob("*.png")) and time.time() < deadline:
        time.sleep(0.1)  # the workers are rendering
    os.kill(proc.pid, signal.SIGKILL)
    err = proc.stderr.read().decode()  # EOF: every worker holding the pipe has exited
    proc.wait()
    assert "Traceback" not in err and "BrokenPipeError" not in err, err[-2000:]


# -- map_Bump ---------------------------------------------------------------------------------------
def _bump_obj(tmp_path, statement):
    write_obj(tmp_path / "m.obj", [plane(2.0, 2)], "m.mtl", "mat")
    (tmp_path / "m.mtl").write_text(f"newmtl mat\n{statement}\n")
    rng = np.random.default_rng(5)
    # a gamma-encoded normal map: not grey, and its texels do not decode to unit vectors
    t = np.clip(rng.normal((150, 150, 220), 25, (8, 8, 3)), 0, 255).astype(np.uint8)
    Image.fromarray(t).save(tmp_path / "ddn.png")
    return tmp_path / "m.obj"


def test_ambiguous_bump_map_warns_and_can_be_told(tmp_path, caplog):
    obj = _bump_obj(tmp_path, "map_Bump ddn.png")
    as_height = scene_from_file(obj).material.normal_map
    assert "ddn.png is a colour image that is neither grey" in caplog.text
    assert "assumed a height map" in caplog.text and "--bump-kind normal" in caplog.text
    caplog.clear()
    told = scene_from_file(obj, bump_kind="normal").material.normal_map
    assert caplog.text == ""
    mtl = scene_from_file(_bump_obj(tmp_path, "map_Bump -pb_kind normal ddn.png")).material.normal_map
    np.testing.assert_array_equal(told, mtl)
    assert told.shape == (8, 8, 3) and not np.allclose(told, as_height, atol=0.01)


# -- GL backends ------------------------------------------------------------------------------------
def test_egl_renderer_after_an_osmesa_renderer(renderer):
    reason = context.backend_missing("osmesa")
    if reason:
        pytest.skip(reason)
    from polarbump_gl.builtin.scenes import builtin_scene

    scene = builtin_scene("torus")
    before = renderer.render(scene, "tbn", (32, 24))
    osmesa = Renderer(backend="osmesa")
    osm = osmesa.render(scene, "tbn", (32, 24))
    after = renderer.render(scene, "tbn", (32, 24))
    fresh = Renderer(backend="egl").render(scene, "tbn", (32, 24))
    for f in (osm, after, fresh):
        assert f.mask.sum() == before.mask.sum() > 200  # the torus covers ~230 of 768 pixels
        # the same llvmpipe behind both: the same float32 results; 1e-6 allows a rounding
        assert np.abs(f.color - before.color)[before.mask].max() < 1e-6


def test_outputs_get_the_usual_file_mode(capsys, tmp_path):
    assert run_cli(capsys, *TORUS, "-o", tmp_path / "f.png")[0] == 0
    umask = os.umask(0)
    os.umask(umask)
    assert (tmp_path / "f.png").stat().st_mode & 0o777 == 0o666 & ~umask  # not mkstemp's 0600
