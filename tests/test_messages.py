"""One error vocabulary, and useful words on success (issue 23, items 3 and 4): errors name the
file, the line and the index as the format counts them; what is not a regular file is named as
what it is; a misspelt name gets the nearest; every path written is printed; a map that does not
look like what it is passed as gets a warning."""

import json
import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.primitives import ASSETS_DIR
from polarbump_gl.formats.loader import MESH_SUFFIXES
from polarbump_gl.methods.registry import METHODS
from scripts.measure_map_kinds import photo_like
from tests.cli_run import run_cli

pytestmark = pytest.mark.gl

TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"


def error_line(code, err) -> str:
    lines = [ln for ln in err.strip().splitlines() if ": warning: " not in ln]
    assert code == 2 and len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# -- item 3: errors in the user's terms ------------------------------------------------------------
@pytest.mark.parametrize(
    ("face", "problem"),
    [
        ("f 1/1 2/2 9/3", "line 7: face index 9 (v) is out of range: the file has 3 v lines"),
        ("f 1/1 2/2 3/9", "line 7: face index 9 (vt) is out of range: the file has 3 vt lines"),
        ("f 1/1 2/2 -4/3", "line 7: face index -4 (v) is out of range: the file has 3 v lines"),
    ],
)
def test_obj_face_index_past_the_end_names_line_and_index_as_the_file_counts(capsys, tmp_path, face, problem):
    (tmp_path / "m.obj").write_text(TRIANGLE + face + "\n")
    code, _, err = run_cli(capsys, "--mesh", tmp_path / "m.obj", "--size", "16x16", "-o", tmp_path / "o.png")
    assert error_line(code, err) == f"render.py: error: {tmp_path / 'm.obj'}: {problem}"


def test_a_folder_given_as_a_mesh_is_named_a_directory_whatever_its_suffix(capsys, tmp_path):
    for name in ("SOMEFOLDER", "looks.obj"):
        (tmp_path / name).mkdir()
        code, _, err = run_cli(capsys, "--mesh", tmp_path / name)
        assert error_line(code, err) == f"render.py: error: {tmp_path / name}: is a directory; give a mesh file"


def test_a_device_given_as_a_mesh_is_named_a_character_device(capsys, tmp_path):
    os.symlink("/dev/zero", tmp_path / "z.obj")
    for path in ("/dev/zero", tmp_path / "z.obj"):
        code, _, err = run_cli(capsys, "--mesh", path)
        assert error_line(code, err) == (
            f"render.py: error: {path}: not a regular file (a character device); give a mesh file on disk"
        )


def test_the_mesh_formats_help_lists_are_the_ones_the_error_lists(capsys, tmp_path):
    (tmp_path / "m.xyz").write_text("x")
    code, _, err = run_cli(capsys, "--mesh", tmp_path / "m.xyz")
    listed = ", ".join(MESH_SUFFIXES)
    assert error_line(code, err).endswith(f"unsupported mesh format .xyz; use one of {listed}")
    assert set(MESH_SUFFIXES) == {".glb", ".gltf", ".obj", ".ply", ".off", ".stl"}
    assert run_cli(capsys, "--help")[0] == 0
    code, out, _ = run_cli(capsys, "--help")
    assert f"mesh file: {listed};" in " ".join(out.split())


def test_a_misspelt_subcommand_suggests_the_nearest(capsys):
    code, _, err = run_cli(capsys, "benchh")
    line = error_line(code, err)
    assert line.startswith("render.py: error: unknown subcommand 'benchh'; did you mean bench? choose from compare,")


def test_a_misspelt_method_suggests_the_nearest_and_the_choices_include_all(capsys):
    code, _, err = run_cli(capsys, "--method", "polr")
    line = error_line(code, err)
    assert line.startswith("render.py: error: --method: unknown method 'polr'; did you mean polar? choose from tbn,")
    assert line.endswith("choose from " + ", ".join([*METHODS, "all"]))


# -- item 4: useful words on success ---------------------------------------------------------------
def test_save_float_paths_are_printed(capsys, tmp_path):
    code, out, _ = run_cli(capsys, "--size", "24x16", "-o", f"{tmp_path}/o/", "--save-float", tmp_path / "f")
    assert code == 0
    for m in ("tbn", "polar"):
        npy = tmp_path / f"f_{m}.npy"
        line = next(ln for ln in out.splitlines() if ln.startswith(m + " "))
        assert line.endswith(f"-> {tmp_path / 'o' / f'default_{m}.png'}, {npy}")
        assert np.load(npy).shape == (16, 24, 3)


def test_turntable_prints_its_float_paths(capsys, tmp_path):
    code, out, _ = run_cli(
        capsys, "--size", "16x16", "--method", "tbn", "--turntable", "2", "-o", f"{tmp_path}/t/", "--save-float",
        f"{tmp_path}/t/",
    )  # fmt: skip
    t = tmp_path / "t"
    assert code == 0
    assert f"tbn          2 frames  -> {t / 'default_tbn_000.png'} .. default_tbn_001.png, " in out
    assert out.splitlines()[0].endswith(f"{t / 'default_tbn_000.npy'} .. default_tbn_001.npy")


def _save(path: Path, texels: np.ndarray) -> Path:
    Image.fromarray(np.rint(texels * 255).astype(np.uint8)).save(path)
    return path


def _warnings(caplog) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.levelname == "WARNING"]


def test_a_photograph_given_as_a_normal_map_is_warned_about(capsys, caplog, tmp_path):
    photo = _save(tmp_path / "photo.png", photo_like(np.random.default_rng(1), 64))
    code, _, err = run_cli(capsys, "--size", "16x16", "--method", "tbn", "-o", f"{tmp_path}/o/", "--normal-map", photo)
    assert code == 0
    (warning,) = _warnings(caplog)
    assert warning.startswith(f"{photo}: given as a normal map, but only ")
    assert "decode to unit vectors pointing out of the surface" in warning


def test_a_colour_normal_map_given_as_a_height_map_is_warned_about(capsys, caplog, tmp_path):
    bumps = ASSETS_DIR / "bumps_normal.png"
    code, _, err = run_cli(capsys, "--size", "16x16", "--method", "tbn", "-o", f"{tmp_path}/o/", "--height-map", bumps)
    assert code == 0
    assert _warnings(caplog) == [
        f"{bumps}: given as a height map, but 100% of its texels are coloured, where a height "
        "map is grey; using the mean of R, G, B. It looks like a normal map: pass it as --normal-map."
    ]


def test_maps_that_are_what_they_are_passed_as_get_no_warning(capsys, caplog, tmp_path):
    grey = _save(tmp_path / "h.png", np.random.default_rng(2).uniform(size=(32, 32)))
    for option, path in (("--normal-map", ASSETS_DIR / "bumps_normal.png"), ("--height-map", grey)):
        code, _, err = run_cli(capsys, "--size", "16x16", "--method", "tbn", "-o", f"{tmp_path}/o/", option, path)
        assert code == 0 and _warnings(caplog) == [], (option, caplog.text)


# -- docs items checked in code: the dense scene, the preview's help at 320x240 -------------------------
def test_dense_is_a_builtin_scene_and_the_benchmarks(capsys, tmp_path):
    from polarbump_gl.builtin.scenes import builtin_scene
    from polarbump_gl.lab.speed_error.run import bench_scene

    dense = builtin_scene("dense")
    assert len(dense.mesh.indices) == len(bench_scene("dense").mesh.indices) == 201_600
    code, out, _ = run_cli(capsys, "--scene", "dense", "--size", "16x12", "--method", "tbn", "-o", f"{tmp_path}/")
    assert code == 0 and out.rstrip().endswith(f"-> {tmp_path / 'dense_tbn.png'}")


def test_the_preview_help_fits_a_320x240_window():
    from polarbump_gl.cli.preview.overlay import FONT_PX, fitted_picture, help_rows, text_picture
    from polarbump_gl.methods.registry import METHODS

    status = "polar-lut4096-nearest - tbn (difference) [12/18] | 123.4 ms | 8.1 FPS | normal scale 1.19"
    rows = help_rows(status, list(METHODS))
    full = text_picture(rows).shape
    assert full[0] > 224 or full[1] > 304  # at the default font size it would be cut off
    limit = (320 - 2 * 8, 240 - 2 * 8)  # the window less the overlay's margin
    pic = fitted_picture(rows, limit)
    assert pic.shape[1] <= limit[0] and pic.shape[0] <= limit[1]
    assert fitted_picture(rows, (1000, 1000)).shape == text_picture(rows, px=FONT_PX).shape  # big: unchanged


def test_mtl_warnings_name_the_line(capsys, caplog, tmp_path):
    from polarbump_gl.builtin.primitives import plane
    from polarbump_gl.formats.obj.writer import write_obj

    write_obj(tmp_path / "m.obj", [plane(2.0, 2)], "m.mtl", "mat")
    (tmp_path / "m.mtl").write_text("newmtl mat\nKd x y z\nnorm gone.png\n")
    code, _, _ = run_cli(
        capsys, "--mesh", tmp_path / "m.obj", "--size", "16x12", "--method", "tbn", "-o", f"{tmp_path}/"
    )
    assert code == 0
    mtl = tmp_path / "m.mtl"
    assert _warnings(caplog)[:2] == [
        f"{mtl}: line 2: cannot read 'Kd x y z'; ignoring it",
        f"{mtl}: line 3: texture {tmp_path / 'gone.png'} not found; rendering without it",
    ]


def test_hard_cases_json_path_is_printed(capsys, tmp_path):
    code, out, _ = run_cli(capsys, "hard-cases", "--case", "3", "--json", tmp_path / "h.json")
    assert code == 0 and out.rstrip().endswith(f"wrote {tmp_path / 'h.json'}")
    assert "3" in json.loads((tmp_path / "h.json").read_text())


def test_a_mesh_given_without_its_option_is_told_the_option(capsys):
    code, _, err = run_cli(capsys, "my model.glb")
    assert error_line(code, err).startswith(
        "render.py: error: unknown subcommand 'my model.glb'; a mesh is given with --mesh "
        "(render.py --mesh 'my model.glb'); choose from compare,"
    )


def test_a_reader_closing_the_pipe_ends_the_run_quietly(tmp_path):
    """`render.py compare | head`: the reader goes away mid-output; the run stops with 141 (as
    SIGPIPE would) and no traceback. The body writes far more than a pipe buffer, so the write
    after the close fails inside it, whatever the timing."""
    import subprocess
    import sys

    code = (
        "from polarbump_gl.cli.entry import run_entry\n"
        "def body(argv):\n"
        "    for i in range(200000):\n"
        "        print('line', i)\n"
        "    return 0\n"
        "raise SystemExit(run_entry('render.py', body))\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert p.stdout.read(10).startswith(b"line 0")
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 141 and err == "", err
