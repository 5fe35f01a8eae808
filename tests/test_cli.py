"""render.py: help, outputs, and one-line errors with exit code 2 for each kind of bad input."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.primitives import plane
from polarbump_gl.formats.obj.writer import write_obj
from polarbump_gl.gl import context
from polarbump_gl.methods.registry import METHODS
from tests.cli_run import run_cli

pytestmark = pytest.mark.gl

ROOT = Path(__file__).resolve().parent.parent


def _obj(tmp_path, name, body):
    p = tmp_path / name
    p.write_text(body)
    return p


def _assert_one_line_error(code, err, *words):
    assert code == 2
    lines = [ln for ln in err.strip().splitlines() if "warning" not in ln]
    assert len(lines) == 1 and lines[0].startswith("render.py")
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_help_lists_methods_and_subcommands():
    out = subprocess.run([sys.executable, "render.py", "--help"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0
    for word in ("--method", "--normal-y", "--save-float", "tbn", "polar", "compare", "--backend"):
        assert word in out.stdout


def test_bad_method_in_a_subprocess_has_no_traceback():
    out = subprocess.run([sys.executable, "render.py", "--method", "nope"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip() == "render.py: error: --method: unknown method 'nope'; choose from " + ", ".join(
        [*METHODS, "all"]
    )


def test_missing_mesh(capsys, tmp_path):
    code, _, err = run_cli(capsys, "--mesh", tmp_path / "none.obj")
    _assert_one_line_error(code, err, "none.obj", "no such file")


def test_missing_and_corrupt_normal_map(capsys, tmp_path):
    code, _, err = run_cli(capsys, "--normal-map", tmp_path / "nm.png", "-o", tmp_path / "x.png")
    _assert_one_line_error(code, err, "nm.png", "no such file")
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\nthis is not a png")
    code, _, err = run_cli(capsys, "--normal-map", bad, "-o", tmp_path / "x.png")
    _assert_one_line_error(code, err, "bad.png", "cannot decode image")


def test_corrupt_mesh(capsys, tmp_path):
    p = tmp_path / "junk.glb"
    p.write_bytes(b"glTF\x02\x00\x00\x00garbage")
    code, _, err = run_cli(capsys, "--mesh", p)
    _assert_one_line_error(code, err, "junk.glb")


def test_mesh_without_uvs_and_without_faces(capsys, tmp_path):
    no_uv = _obj(tmp_path, "nouv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    code, _, err = run_cli(capsys, "--mesh", no_uv)
    _assert_one_line_error(code, err, "nouv.obj", "no UV")
    no_faces = _obj(tmp_path, "nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n")
    code, _, err = run_cli(capsys, "--mesh", no_faces)
    _assert_one_line_error(code, err, "nofaces.obj")


def test_nan_vertex(capsys, tmp_path):
    p = _obj(tmp_path, "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    code, _, err = run_cli(capsys, "--mesh", p)
    _assert_one_line_error(code, err, "nan.obj", "NaN or Inf")


@pytest.mark.parametrize("size", ["0x10", "16385x8", "axb"])
def test_bad_size(capsys, size):
    code, _, err = run_cli(capsys, "--size", size)
    _assert_one_line_error(code, err, "--size")


def test_unknown_backend(capsys):
    code, _, err = run_cli(capsys, "--backend", "vulkan")
    _assert_one_line_error(code, err, "--backend", "vulkan")


def test_no_context_names_the_missing_libraries(capsys, monkeypatch, tmp_path):
    def fail():
        raise OSError("cannot open shared object")

    monkeypatch.setattr(context, "_egl", fail)
    monkeypatch.setattr(context, "_osmesa", fail)
    code, _, err = run_cli(capsys, "-o", tmp_path / "x.png")
    _assert_one_line_error(code, err, "libegl1", "libegl-mesa0", "libgl1-mesa-dri", "libosmesa6")


def test_refuses_to_overwrite_an_input(capsys, tmp_path):
    nm = tmp_path / "nm.png"
    Image.new("RGB", (4, 4), (128, 128, 255)).save(nm)
    before = nm.read_bytes()
    code, _, err = run_cli(capsys, "--normal-map", nm, "--method", "tbn", "-o", nm)
    _assert_one_line_error(code, err, "nm.png", "overwrite")
    assert nm.read_bytes() == before


def test_outputs_png_float_and_creates_folders(capsys, tmp_path):
    mesh = plane(2.0, 2)
    write_obj(tmp_path / "quad.obj", [mesh], "none.mtl", "none")
    out = tmp_path / "new" / "dir" / "q.png"
    npy = tmp_path / "f" / "q.npy"
    code, stdout, _ = run_cli(
        capsys,
        "--mesh",
        tmp_path / "quad.obj",
        "--method",
        "tbn",
        "-o",
        out,
        "--save-float",
        npy,
        "--size",
        "40x30",
        "--eye",
        "0,0,3",
        "--light-dir",
        "0,0,1",
        "--ambient",
        "0",
        "--kd",
        "1",
        "--ks",
        "0",
        "--background",
        "1,0,0",
    )
    assert code == 0 and out.exists() and "tbn" in stdout
    f = np.load(npy)
    assert f.shape == (30, 40, 3) and f.dtype == np.float32
    assert np.isnan(f[0, 0]).all()  # the corner is background
    # a flat quad facing the light head-on with no normal map: I = k_d * C * 1 = 0.75 exactly
    # (C is the default base colour); float32 shading, so 1e-6
    assert np.abs(f[15, 20] - 0.75).max() < 1e-6
    png = np.asarray(Image.open(out))
    assert tuple(png[0, 0]) == (255, 0, 0)  # the background colour, row 0 at the top
    # sRGB encoding of 0.75 linear is 0.8808 -> 225 in 8 bits
    assert tuple(png[15, 20]) == (225, 225, 225)


def test_outputs_never_overwrite_a_file_the_mesh_referenced(capsys, tmp_path):
    """The MTL's normal map is an input even though the command line never named it."""
    import shutil

    for name in ("default.obj", "default.mtl", "bumps_normal.png"):
        shutil.copy(ROOT / "assets" / name, tmp_path / name)
    nm = tmp_path / "bumps_normal.png"
    before = nm.read_bytes()
    code, _, err = run_cli(capsys, "--mesh", tmp_path / "default.obj", "--method", "tbn", "--size", "32x24", "-o", nm)
    _assert_one_line_error(code, err, "bumps_normal.png", "overwrite")
    assert nm.read_bytes() == before


def test_nothing_in_view_is_a_warning_for_render_and_an_error_for_compare(capsys, caplog, tmp_path):
    away = ("--eye", "0,0,5", "--target", "0,0,10", "--size", "32x24")
    code, _, _ = run_cli(capsys, *away, "-o", tmp_path / "x.png")
    assert code == 0 and "no pixel of default is in view" in caplog.text
    assert not (tmp_path / "x_diff.png").exists()  # no difference of two empty frames
    code, _, err = run_cli(capsys, "compare", *away, "-o", tmp_path / "c")
    _assert_one_line_error(code, err, "no pixel of default is in view")


@pytest.mark.parametrize("option", ["--normal-scale", "--fov", "--kd"])
def test_non_finite_numbers_are_refused(capsys, option):
    code, _, err = run_cli(capsys, option, "nan")
    _assert_one_line_error(code, err, option)


def _binary_ply(path, face):
    """A unit quad as binary little-endian PLY with UVs (s, t), as trimesh and Blender write it."""
    import struct

    verts = [(-0.5, -0.5, 0, 0, 0), (0.5, -0.5, 0, 1, 0), (-0.5, 0.5, 0, 0, 1), (0.5, 0.5, 0, 1, 1)]
    head = (
        b"ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        b"property float z\nproperty float s\nproperty float t\nelement face 2\n"
        b"property list uchar int vertex_indices\nend_header\n"
    )
    body = b"".join(struct.pack("<5f", *v) for v in verts)
    body += b"".join(struct.pack("<B3i", 3, *f) for f in ((0, 1, 3), face))
    path.write_bytes(head + body)


def test_binary_ply_renders_and_a_bad_index_is_refused(capsys, tmp_path):
    good, bad = tmp_path / "quad.ply", tmp_path / "bad.ply"
    _binary_ply(good, (0, 3, 2))
    _binary_ply(bad, (0, 3, 7))
    npy = tmp_path / "q.npy"
    code, _, _ = run_cli(
        capsys,
        "--mesh",
        good,
        "--method",
        "tbn",
        "--size",
        "40x30",
        "--eye",
        "0,0,3",
        "--light-dir",
        "0,0,1",
        "--ambient",
        "0",
        "--kd",
        "1",
        "--ks",
        "0",
        "-o",
        tmp_path / "q.png",
        "--save-float",
        npy,
    )
    assert code == 0
    # the quad faces the light head-on, no normal map: k_d * C = 0.75 (float32 shading, 1e-6)
    assert np.abs(np.load(npy)[15, 20] - 0.75).max() < 1e-6
    code, _, err = run_cli(capsys, "--mesh", bad, "--size", "40x30")
    _assert_one_line_error(code, err, "bad.ply", "out of range")


def skip_without(backend):
    """Skip, with the reason, on a machine without the backend's library (libosmesa6, say)."""
    reason = context.backend_missing(backend)
    if reason:
        pytest.skip(reason)


def test_a_missing_osmesa_skips_with_its_reason(monkeypatch):
    def no_library(name):
        raise OSError(f"{name}: cannot open shared object file")

    monkeypatch.setattr(context.ctypes, "CDLL", no_library)
    with pytest.raises(pytest.skip.Exception) as info:
        skip_without("osmesa")
    assert str(info.value) == "no osmesa library on this machine: OSMesa needs libosmesa6"


@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_each_backend_renders_the_same_frame(renderer, tmp_path, backend):
    """OSMesa is the fallback: it must give the frame EGL gives (CI installs libosmesa6)."""
    from polarbump_gl.builtin.scenes import builtin_scene

    skip_without(backend)

    npy = tmp_path / "f.npy"
    out = subprocess.run(
        [
            sys.executable,
            "render.py",
            "--scene",
            "torus",
            "--method",
            "tbn",
            "--size",
            "96x72",
            "--backend",
            backend,
            "-v",
            "-o",
            str(tmp_path / "f.png"),
            "--save-float",
            str(npy),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    assert f"OpenGL {backend}: " in out.stdout and "Core Profile" in out.stdout  # --verbose names the GL
    f = renderer.render(builtin_scene("torus"), "tbn", (96, 72))
    got = np.load(npy)
    assert (np.isnan(got[..., 0]) == ~f.mask).all()
    # the same llvmpipe behind both backends: the same float32 results; 1e-6 allows a rounding
    assert np.nanmax(np.abs(got - f.color)) < 1e-6


def test_background_outside_0_1_is_refused(capsys, tmp_path):
    code, _, err = run_cli(capsys, "--background", "2,0,0", "-o", tmp_path / "x.png")
    _assert_one_line_error(code, err, "--background", "0..1")
    assert not (tmp_path / "x_tbn.png").exists()
