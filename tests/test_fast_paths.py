"""The fast paths against the ones they replaced: the previous implementations are kept here as
oracles (np.add.at scatters, np.unique(axis=0) welds, the exact polar-axis search, trimesh's
OBJ reader and vertex normals, np.linalg.norm decoding, a binary-search sRGB encoder).

Tolerances: the GPU reads every vertex attribute as float32, so "the same" means equal to
within float32 rounding, 2**-24 (6e-8) relative on unit vectors. Where the new code performs
the same floating-point operations in the same order the test asserts bit equality instead."""

from __future__ import annotations

import io

import numpy as np
import pytest

import polarbump_gl.formats.maps.decode as map_decode
import polarbump_gl.formats.maps.png16 as png16
import polarbump_gl.formats.obj.reader as obj_reader
from polarbump_gl import equal_rows
from polarbump_gl.builtin import primitives
from polarbump_gl.formats.loader import load_mesh_file
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.formats.srgb import SRGB8_EDGES
from polarbump_gl.geometry import polar_frame
from polarbump_gl.progress import Stage
from polarbump_gl.scene.mesh import Mesh, angle_weighted_normals, smooth_normals
from polarbump_gl.vectors import length3, unit_rows
from tests.test_heightmap import _filtered_png16

F32 = 2.0**-24  # float32 rounding of a unit-length component (half an ulp of 1.0)


def _meshes() -> list[Mesh]:
    quad = primitives.plane(1.0, 3)
    mirrored = Mesh(quad.positions, quad.normals, np.column_stack([1 - quad.uvs[:, 0], quad.uvs[:, 1]]), quad.indices)
    sliver = Mesh(  # a zero-area face and a collinear-UV face beside a good one
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0], [1, 1, 0]],
        None,
        [[0, 0], [1, 0], [0, 1], [0.5, 0], [1, 0]],
        [[0, 1, 2], [0, 1, 3], [1, 4, 2]],
    )
    return [
        primitives.uv_sphere(1.0, 48, 24),
        primitives.torus(),
        primitives.dome(1.0, 32, 12),
        mirrored,
        sliver,
        *primitives.default_meshes(),
    ]


# -- the previous implementations ----------------------------------------------------------
def _previous_smooth_normals(positions, indices):
    p = positions[indices]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    acc = np.zeros_like(positions)
    for k in range(3):
        np.add.at(acc, indices[:, k], face_n)
    acc[np.linalg.norm(acc, axis=1) == 0] = (0.0, 0.0, 1.0)
    return acc / np.linalg.norm(acc, axis=1, keepdims=True)


def _previous_choose_axis(normals, candidates=polar_frame.CANDIDATES):
    """The exact search as it was: np.unique directions, every candidate against all of them."""
    n = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    n = np.unique(np.where((n[:, 1:2] < 0) | ((n[:, 1:2] == 0) & (n[:, 0:1] < 0)), -n, n), axis=0)
    cands = np.vstack([[0.0, 1.0, 0.0], polar_frame.fibonacci_sphere(candidates)])
    score = polar_frame.max_abs_dot(cands, n)
    k = int(np.argmin(score))
    ring = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    step = np.sqrt(4.0 * np.pi / candidates)
    return polar_frame._ring_refine(cands[k], score[k], n, step, ring)


# -- normals and tangents ---------------------------------------------------------------------
@pytest.mark.parametrize("mesh", _meshes(), ids=lambda m: m.name)
def test_smooth_normals_match_the_add_at_version(mesh):
    new, old = smooth_normals(mesh.positions, mesh.indices), _previous_smooth_normals(mesh.positions, mesh.indices)
    assert np.abs(new - old).max() <= F32  # bincount sums in another order: a few float64 ulps


def _needle() -> Mesh:
    """A face with a corner angle under trimesh's 1e-8 (its angles count as zero) beside a good
    face: the needle's lone vertex has no weight, so its corner weighs 1 (trimesh's sliver rule)."""
    return Mesh(
        [[0, 0, 0], [1, 0, 0], [1, 1e-9, 0], [0, 1, 0]],
        None,
        [[0, 0], [1, 0], [1, 0.5], [0, 1]],
        [[0, 1, 2], [0, 1, 3]],
    )


@pytest.mark.parametrize("mesh", _meshes() + [_needle()], ids=lambda m: m.name)
def test_angle_weighted_normals_match_trimesh(mesh):
    trimesh = pytest.importorskip("trimesh")
    tm = trimesh.Trimesh(mesh.positions, mesh.indices, process=False)
    expected = np.asarray(tm.vertex_normals)
    got = angle_weighted_normals(mesh.positions, mesh.indices)
    assert got.shape == expected.shape
    assert np.abs(got - expected).max() <= F32  # same formula; sums in another order


def test_length3_is_np_linalg_norm_bit_for_bit():
    v = np.random.default_rng(5).standard_normal((5000, 3)) * np.logspace(-150, 150, 5000)[:, None]
    assert np.array_equal(length3(v), np.linalg.norm(v, axis=-1, keepdims=True))
    assert np.array_equal(unit_rows(v)[0], v / np.linalg.norm(v, axis=-1, keepdims=True))


def test_row_groups_partition_equals_np_unique_even_on_hash_collisions(monkeypatch):
    keys = np.random.default_rng(1).integers(-3, 3, (20000, 5))
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    for collide in (False, True):
        if collide:  # every row hashes alike: the exact fallback must give the same partition
            monkeypatch.setattr(equal_rows, "_hash", lambda k: np.zeros(len(k), np.uint64))
        group, firsts = equal_rows.row_groups(keys)
        assert np.array_equal(group[first[inverse.reshape(-1)]], group)  # same classes ...
        assert len(firsts) == len(first) and np.array_equal(np.sort(firsts), np.sort(first))  # ... same count


def test_row_ids_partition_equals_np_unique_even_on_hash_collisions(monkeypatch):
    keys = np.random.default_rng(2).integers(-3, 3, (20000, 5))
    inverse = np.unique(keys, axis=0, return_inverse=True)[1].reshape(-1)
    for collide in (False, True):
        if collide:  # every row hashes alike: the fallback must give the same partition
            monkeypatch.setattr(equal_rows, "_hash", lambda k: np.zeros(len(k), np.uint64))
        ids = equal_rows.row_ids(keys)
        pairs = np.unique(np.column_stack([ids, inverse]), axis=0)
        assert len(pairs) == ids.max() + 1 == inverse.max() + 1  # a bijection between the classes


# -- the polar axis search ------------------------------------------------------------------
@pytest.mark.parametrize("mesh", _meshes()[:4], ids=lambda m: m.name)
def test_polar_axis_exact_path_matches_the_previous_search(mesh):
    a_new, cos_new = polar_frame.choose_axis(mesh.normals)
    a_old, cos_old = _previous_choose_axis(mesh.normals)
    a_old = -a_old if a_old[1] < 0 else a_old
    # the same candidates scored against the same directions (in another order; max is exact)
    assert np.abs(a_new - a_old).max() < 1e-12 and abs(cos_new - cos_old) < 1e-12


def test_polar_axis_on_many_normals_is_coarse_then_exact():
    pos, nrm, uv, idx = _wavy_grid(220)  # 48,400 distinct normals: over EXACT_LIMIT
    assert len(nrm) > polar_frame.EXACT_LIMIT
    a, cos_min = polar_frame.choose_axis(nrm)
    n = nrm / np.linalg.norm(nrm, axis=1, keepdims=True)
    assert cos_min == pytest.approx(np.abs(n @ a).max(), abs=1e-15)  # the reported figure is exact
    _, cos_exact = _previous_choose_axis(nrm)
    # the lattice moves a direction by <= sqrt(3)/2/GRID rad; the polish recovers most of it
    assert np.degrees(np.arccos(cos_min)) >= np.degrees(np.arccos(cos_exact)) - 0.5
    a2 = polar_frame.second_axis(nrm, a)
    assert abs(a2 @ a) < 1e-12


# -- OBJ -----------------------------------------------------------------------------------------
def _wavy_grid(n):
    from polarbump_gl.lab.scaling.cases import grid

    return grid(n)


def _corners(mesh):
    i = mesh.indices.reshape(-1)
    return mesh.positions[i], mesh.uvs[i], mesh.normals[i]


def _load_both(path, monkeypatch):
    fast = load_mesh_file(path)
    assert obj_reader.read_obj(path) is not None  # the fast path really ran
    with monkeypatch.context() as m:
        m.setattr("polarbump_gl.formats.obj.load.read_obj", lambda p, *a: None)  # trimesh's path
        slow = load_mesh_file(path)
    return fast, slow


def _same(fast, slow):
    assert len(fast.mesh.positions) == len(slow.mesh.positions)  # one vertex per (v, vt, vn) triple
    assert len(fast.mesh.indices) == len(slow.mesh.indices)
    for a, b in zip(_corners(fast.mesh), _corners(slow.mesh)):
        assert np.abs(a - b).max() <= F32  # the same numbers parsed; normals recomputed if absent
    fm_a, fm_b = fast.mesh.face_materials, slow.mesh.face_materials
    assert (fm_a is None and fm_b is None) or np.array_equal(fm_a, fm_b)
    assert [m.name for m in fast.materials] == [m.name for m in slow.materials]


def test_fast_obj_matches_trimesh_on_the_committed_asset(monkeypatch):
    _same(*_load_both(primitives.ASSETS_DIR / "default.obj", monkeypatch))


def _write(tmp_path, name, text, mtl=None):
    if mtl:
        (tmp_path / "m.mtl").write_text(mtl)
    p = tmp_path / name
    p.write_text(text)
    return p


def _grid_obj(n=6, faces="vtn", quads=False, shuffle=False):
    pos, nrm, uv, idx = _wavy_grid(n)
    rng = np.random.default_rng(2)
    pt = rng.permutation(len(uv)) if shuffle else np.arange(len(uv))  # vt stored in another order
    inv = np.argsort(pt)
    out = io.StringIO()
    out.write("".join(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in pos))
    out.write("".join(f"vt {u:.6f} {v:.6f}\n" for u, v in uv[pt]))
    out.write("".join(f"vn {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in nrm))
    if quads:
        side = n
        g = np.arange(n * n).reshape(n, n)
        idx = np.column_stack([g[:-1, :-1].ravel(), g[:-1, 1:].ravel(), g[1:, 1:].ravel(), g[1:, :-1].ravel()])
        del side
    for f in idx:
        if faces == "vtn":
            out.write("f " + " ".join(f"{a + 1}/{inv[a] + 1}/{a + 1}" for a in f) + "\n")
        else:
            out.write("f " + " ".join(f"{a + 1}/{inv[a] + 1}" for a in f) + "\n")
    return out.getvalue()


@pytest.mark.parametrize(
    "kind",
    ["triangles", "separate-vt-indices", "quads", "no-normals", "no-normals-quads"],
)
def test_fast_obj_matches_trimesh_on_generated_files(tmp_path, monkeypatch, kind):
    text = _grid_obj(
        faces="vt" if kind.startswith("no-normals") else "vtn",
        quads="quads" in kind,
        shuffle=kind == "separate-vt-indices",
    )
    _same(*_load_both(_write(tmp_path, "g.obj", text), monkeypatch))


def test_fast_obj_matches_trimesh_with_materials_and_noise_lines(tmp_path, monkeypatch):
    mtl = "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n"
    body = _grid_obj(5).split("\n")
    faces = [ln for ln in body if ln.startswith("f ")]
    rest = [ln for ln in body if ln and not ln.startswith("f ")]
    text = "\r\n".join(
        ["# comment", "mtllib m.mtl", "o thing", *rest, "g part", "s 1", "usemtl blue", *faces[:10], "", "usemtl red"]
        + faces[10:30]
        + ["usemtl blue", *faces[30:]]
    )  # CRLF line ends, no newline at the end
    fast, slow = _load_both(_write(tmp_path, "m.obj", text, mtl), monkeypatch)
    _same(fast, slow)
    assert [m.name for m in fast.materials] == ["blue", "red"]
    assert np.bincount(fast.mesh.face_materials).tolist() == [len(faces) - 20, 20]


@pytest.mark.parametrize(
    "text",
    [
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf -3/-3 -2/-2 -1/-1\n",  # relative indices
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 2 0\nvt 0 0\nf 1/1 2/1 3/1 4/1 5/1\n",  # a pentagon
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 1/1 2/1 3/1 4/1\n",  # mixed tri/quad
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nl 1 2\nf 1/1 2/1 3/1\n",  # a polyline
        "v 0 0 0\n  v 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n",  # a line with leading blanks
        "v 0 0 nan\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n",  # NaN spelled out
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 4/1\n",  # an index past the end
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",  # no UVs
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2//1 3/1\n",  # mixed corner layouts
        "v 0 0 0 \\\n\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n",  # a line continuation
    ],
)
def test_odd_obj_files_are_left_to_trimesh(text):
    assert obj_reader.parse_obj(text.encode()) is None


# -- maps ------------------------------------------------------------------------------------
def test_decode_in_bands_is_the_whole_image_formula_bit_for_bit(monkeypatch):
    t = np.random.default_rng(3).random((37, 50, 3))
    t[0, :4] = 0.5  # mid-grey: not a normal
    for scale, y_up in ((1.0, True), (0.0, False), (2.5, True)):
        n = 2.0 * t - 1.0
        ok = np.linalg.norm(n, axis=2, keepdims=True) >= map_decode.NOT_A_NORMAL
        n[:, :, :2] *= scale
        n[:, :, 1] *= 1.0 if y_up else -1.0
        length = np.linalg.norm(n, axis=2, keepdims=True)
        ok &= length > 1e-6
        expected = np.where(ok, n / np.where(ok, length, 1.0), map_decode.FLAT_NORMAL).astype(np.float32)
        monkeypatch.setattr(map_decode, "_DECODE_TEXELS", 128)  # bands of 2 rows
        assert np.array_equal(map_decode.decode_normal_map(t, "t", scale, y_up), expected)


def test_row_filters_match_the_general_unfilter(tmp_path):
    px = np.random.default_rng(4).integers(0, 65536, (23, 17, 3)).astype(np.uint16)
    data = _filtered_png16(px, [0, 1, 2, 1, 2, 0] * 3 + [2, 2, 1, 1, 0])
    (tmp_path / "f.png").write_bytes(data)
    assert np.array_equal(png16.read_png16(tmp_path / "f.png"), px)  # the row-vector path
    general = _filtered_png16(px, [4, 3] + [0, 1, 2, 1, 2, 0] * 3 + [2, 2, 1])  # Paeth/Avg: the sweep
    (tmp_path / "g.png").write_bytes(general)
    assert np.array_equal(png16.read_png16(tmp_path / "g.png"), px)


@pytest.mark.parametrize("channels,bits", [(3, 16), (4, 16), (1, 8), (3, 8), (4, 8)])
def test_pyspng_gives_what_the_previous_decoders_give(tmp_path, monkeypatch, channels, bits):
    pytest.importorskip("pyspng")
    from PIL import Image

    monkeypatch.setattr(png16, "_SPNG_MIN_8BIT", 0)
    px = np.random.default_rng(6).integers(0, 2**bits, (19, 29, channels)).astype(np.uint16 if bits == 16 else np.uint8)
    p = tmp_path / "m.png"
    if bits == 16:
        png16.write_png16(p, px)
        expected = png16.read_png16(p)
    else:
        Image.fromarray(px[:, :, 0] if channels == 1 else px).save(p)
        expected = np.asarray(Image.open(p)).reshape(px.shape)
    got = png16.read_png_fast(p)
    assert got is not None and got.dtype == expected.dtype and np.array_equal(got, expected)
    assert np.array_equal(map_decode.load_image(p), expected / float(2**bits - 1))


def test_srgb8_table_matches_the_binary_search():
    x = np.concatenate(
        [np.linspace(-0.1, 1.1, 600_000), SRGB8_EDGES, np.nextafter(SRGB8_EDGES, 0), [np.nan, np.inf, -np.inf]]
    )
    x = x[: len(x) // 3 * 3].reshape(-1, 1, 3)
    mask = np.ones(x.shape[:2], bool)
    expected = np.searchsorted(SRGB8_EDGES, np.nan_to_num(x), side="right").astype(np.uint8)
    for arr in (x, x.astype(np.float32)):
        exp = expected if arr.dtype == np.float64 else np.searchsorted(SRGB8_EDGES, np.nan_to_num(arr), "right")
        assert np.array_equal(to_srgb8(arr, mask), exp.astype(np.uint8))


# -- progress ---------------------------------------------------------------------------------
class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_stage_shows_a_line_on_a_terminal_only_when_work_is_long():
    import time

    tty = _Tty()
    with Stage("reading big.obj", stream=tty, after=0.05):
        time.sleep(0.3)
    assert tty.getvalue().startswith("\rreading big.obj ...") and tty.getvalue().endswith(", done\n")
    quick, log = _Tty(), io.StringIO()
    with Stage("reading small.obj", stream=quick, after=5.0):
        pass
    with Stage("reading big.obj", stream=log, after=0.0):
        time.sleep(0.1)
    assert quick.getvalue() == "" and log.getvalue() == ""  # quick work, or not a terminal: nothing


def test_files_left_to_trimesh_get_its_normals_without_its_python_loop(tmp_path):
    """In smoothing group 1 (a grid without UV seams: by position is by vertex) the normals are
    trimesh's vertex normals; without `s` the faces are flat, as OBJ defines."""
    trimesh = pytest.importorskip("trimesh")
    text = _grid_obj(6, faces="vt") + "f 1/1 2/2 8/8 7/7\n"  # a quad among triangles: trimesh's path
    p = _write(tmp_path, "mixed.obj", "s 1\n" + text)
    assert obj_reader.read_obj(p) is None
    mesh = load_mesh_file(p).mesh
    tm = trimesh.load(p, process=False)
    expected = np.asarray(tm.vertex_normals)[np.asarray(tm.faces).reshape(-1)]
    assert np.abs(mesh.normals[mesh.indices.reshape(-1)] - expected).max() <= F32
    flat = load_mesh_file(_write(tmp_path, "flat.obj", text))
    expected = np.repeat(np.asarray(tm.face_normals), 3, axis=0)
    assert flat.flat_faces == len(tm.faces)
    assert np.abs(flat.mesh.normals[flat.mesh.indices.reshape(-1)] - expected).max() <= F32
