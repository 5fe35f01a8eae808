"""OBJ and MTL as sculpting tools and exporters write them (issue 18): padding around the text,
smoothing groups without vn, and the normal-map keys. Each test failed on the tree before."""

import io
import logging

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.primitives import bump_normals, encode_normals_8bit, plane, uv_sphere
from polarbump_gl.cli.batch.plan import item_argv, item_parser
from polarbump_gl.formats.loader import load_mesh_file, scene_from_file
from polarbump_gl.formats.maps.decode import decode_normal_map, load_image
from polarbump_gl.formats.obj import reader as obj_reader
from polarbump_gl.formats.obj.writer import write_obj
from tests.cli_run import run_cli

pytestmark = pytest.mark.gl

# float32-parsed coordinates compared after float64 maths: 1e-6 covers the rounding
TOL = 1e-6


def _png(path, pixels):
    buf = io.BytesIO()
    Image.fromarray(np.asarray(pixels, np.uint8)).save(buf, format="PNG")
    path.write_bytes(buf.getvalue())


def _sphere_obj(path, s_lines=("s 1",), mtl="m.mtl"):
    """A UV sphere written without vn as a sculpting tool exports a mesh: one `v` per position
    (the u seam and the poles share theirs), one `vt` per UV, v/vt corners."""
    m = uv_sphere(1.0, 16, 8)
    pos, pid = np.unique(np.round(m.positions, 9) + 0.0, axis=0, return_inverse=True)
    pid = pid.reshape(-1)
    lines = [f"mtllib {mtl}", "usemtl mat"] + [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in pos]
    lines += [f"vt {u:.9g} {v:.9g}" for u, v in m.uvs]
    faces = ["f " + " ".join(f"{pid[k] + 1}/{k + 1}" for k in f) for f in m.indices]
    half = len(faces) // 2
    if len(s_lines) == 2:  # the first half in one setting, the second in the other
        lines += [s_lines[0], *faces[:half], s_lines[1], *faces[half:]]
    else:
        lines += [*s_lines, *faces]
    path.write_text("\n".join(lines) + "\n")
    return path


def _normal_mtl(folder, key="norm", opts=""):
    _png(folder / "n.png", np.asarray(encode_normals_8bit(bump_normals(32, 2))))
    (folder / "m.mtl").write_text(f"newmtl mat\n{key} {opts}n.png\n")


def _angles_deg(a, b):
    return np.degrees(np.arccos(np.clip(np.sum(a * b, axis=1), -1.0, 1.0)))


# -- padding: the test that decides binary-ness ------------------------------------------------


@pytest.mark.parametrize("fast", [True, False])
def test_trailing_nul_bom_crlf_and_blanks_are_padding_not_binary(capsys, tmp_path, monkeypatch, fast):
    """ZBrush ends its OBJ with a NUL; editors add a BOM, CRLF and trailing blanks. The file
    renders (exit 0) with the same mesh as the clean file, through either reader."""
    write_obj(tmp_path / "clean.obj", [plane(2.0, 2)], "m.mtl", "mat")
    (tmp_path / "m.mtl").write_text("newmtl mat\n")
    raw = (tmp_path / "clean.obj").read_bytes()
    noisy = tmp_path / "zbrush.obj"
    noisy.write_bytes(b"\xef\xbb\xbf" + raw.replace(b"\n", b" \t\r\n") + b"\0\0")
    if fast:
        assert obj_reader.read_obj(noisy) is not None  # the fast reader takes it
    else:
        monkeypatch.setattr("polarbump_gl.formats.obj.load.read_obj", lambda p, *a: None)
    clean, got = load_mesh_file(tmp_path / "clean.obj").mesh, load_mesh_file(noisy).mesh
    assert np.abs(clean.positions - got.positions).max() <= TOL and np.array_equal(clean.indices, got.indices)
    code, _, err = run_cli(capsys, "--mesh", noisy, "--size", "32x24", "-o", tmp_path / "out.png")
    assert code == 0 and "binary" not in err, err


def test_a_nul_inside_the_text_is_binary_and_the_error_says_where(capsys, tmp_path):
    p = tmp_path / "m.obj"
    p.write_bytes(b"v 0 0 0\nv 1 0 0\n\0v 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n")
    code, _, err = run_cli(capsys, "--mesh", p, "--size", "32x24")
    lines = [ln for ln in err.strip().splitlines() if ": warning: " not in ln]
    assert code == 2 and len(lines) == 1 and "Traceback" not in err
    assert lines[0].endswith("m.obj: holds binary data; an OBJ file is text (byte 0x00 at offset 16)"), lines[0]


# -- smoothing groups without vn ------------------------------------------------------------


def test_no_vn_and_no_smoothing_group_is_flat_with_a_note(tmp_path, caplog):
    """OBJ's default without `s`: flat faces. A normal-mapped mesh gets a one-line note saying
    why it looks faceted and how to smooth it."""
    _normal_mtl(tmp_path)
    path = _sphere_obj(tmp_path / "m.obj", s_lines=())
    mf = load_mesh_file(path)
    mesh = mf.mesh
    p = mesh.positions[mesh.indices]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    face_n /= np.linalg.norm(face_n, axis=1, keepdims=True)
    for k in range(3):  # every corner carries its face's normal
        assert _angles_deg(mesh.normals[mesh.indices[:, k]], face_n).max() < 1e-4
    assert mf.flat_faces == len(mesh.indices)
    with caplog.at_level(logging.WARNING, logger="polarbump_gl"):
        scene_from_file(path)
    notes = [r.getMessage() for r in caplog.records if "smoothing group" in r.getMessage()]
    assert len(notes) == 1 and "\n" not in notes[0] and "--smooth-normals" in notes[0], notes
    assert f"{len(mesh.indices)} of {len(mesh.indices)} triangles" in notes[0]


def _seam_spread(mesh) -> float:
    """The largest difference between the normals of two vertices at one position (a UV
    seam, a pole): 0 where normals are by position."""
    _, inv = np.unique(np.round(mesh.positions, 9), axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    worst = 0.0
    for g in np.flatnonzero(np.bincount(inv) > 1):
        n = mesh.normals[inv == g]
        worst = max(worst, float(np.abs(n - n[0]).max()))
    return worst


@pytest.mark.parametrize("how", ["s 1", "--smooth-normals"])
def test_smoothing_group_is_smooth_by_position_across_uv_seams(tmp_path, how):
    path = _sphere_obj(tmp_path / "m.obj", s_lines=("s 1",) if how == "s 1" else ("s off",))
    mf = load_mesh_file(path, smooth_normals=how == "--smooth-normals")
    assert mf.flat_faces == 0
    # the sphere's u seam and poles: every vertex at a position has the same normal
    assert _seam_spread(mf.mesh) == 0.0  # one normal per (position, group), copied to each vertex
    radial = mf.mesh.positions / np.linalg.norm(mf.mesh.positions, axis=1, keepdims=True)
    # a 16 x 8 sphere's angle-weighted normals lean from the radial by the facet size at most
    assert _angles_deg(mf.mesh.normals, radial).max() < 12.0


def test_faces_in_no_group_stay_flat_beside_a_smooth_group(tmp_path):
    mf = load_mesh_file(_sphere_obj(tmp_path / "m.obj", s_lines=("s 2", "s off")))
    n_faces = len(mf.mesh.indices)
    assert mf.flat_faces == n_faces - n_faces // 2  # the second half, after `s off`


def test_smooth_normals_option_and_batch_key(capsys, tmp_path):
    _normal_mtl(tmp_path)
    path = _sphere_obj(tmp_path / "m.obj", s_lines=())
    code, _, err = run_cli(capsys, "--mesh", path, "--smooth-normals", "--size", "32x24", "-o", tmp_path / "o.png")
    assert code == 0 and "smoothing group" not in err, err
    argv = item_argv({"mesh": "m.obj", "smooth-normals": True}, tmp_path, tmp_path)
    assert "--smooth-normals" in argv and item_parser().parse_args(argv).smooth_normals is True


# -- MTL normal and bump keys --------------------------------------------------------------


@pytest.mark.parametrize("key", ["map_normal", "map_Normal", "norm", "map_Kn"])
def test_normal_map_keys_exporters_write_are_read(tmp_path, key):
    _normal_mtl(tmp_path, key)
    write_obj(tmp_path / "m.obj", [plane(2.0, 2)], "m.mtl", "mat")
    mat = scene_from_file(tmp_path / "m.obj").material
    expected = decode_normal_map(load_image(tmp_path / "n.png"), "n.png")
    assert mat.normal_map is not None and np.abs(mat.normal_map - expected).max() <= 1e-7


def test_bm_on_a_normal_map_is_its_strength(tmp_path):
    """-bm on a normal-map key scales the map's xy, as Blender writes and reads it."""
    _normal_mtl(tmp_path, "map_normal", "-bm 0.5 ")
    write_obj(tmp_path / "m.obj", [plane(2.0, 2)], "m.mtl", "mat")
    mat = scene_from_file(tmp_path / "m.obj").material
    expected = decode_normal_map(load_image(tmp_path / "n.png"), "n.png", 0.5)
    assert np.abs(mat.normal_map - expected).max() <= 1e-7
    assert np.abs(mat.normal_map - decode_normal_map(load_image(tmp_path / "n.png"), "n.png")).max() > 0.1


def test_an_unknown_map_key_is_named_in_a_warning(tmp_path, caplog):
    _png(tmp_path / "x.png", np.full((2, 2, 3), 128))
    (tmp_path / "m.mtl").write_text("newmtl mat\nmap_Nrm x.png\nmap_Ks x.png\nmap_Nrm x.png\n")
    write_obj(tmp_path / "m.obj", [plane(2.0, 2)], "m.mtl", "mat")
    with caplog.at_level(logging.WARNING, logger="polarbump_gl"):
        scene_from_file(tmp_path / "m.obj")
    named = [r.getMessage() for r in caplog.records if "unknown texture key" in r.getMessage()]
    assert len(named) == 1 and "map_Nrm" in named[0] and "material mat" in named[0], named  # once; map_Ks is known
