"""The green channel's second witness (polarbump_gl/check/smoothing.py): the low-poly's smoothing
baked into the map, on a smooth-shaded cap of flat faces baked as a baker bakes a flat high-poly."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.check import asset, check_asset, green
from polarbump_gl.check.smoothing import smoothing_witness
from polarbump_gl.formats.gltf.writer import write_glb
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.mikktspace import corner_tangents
from polarbump_gl.vectors import unit_rows

K, SIZE = 8, 256  # 8 x 8 quads, a 256^2 map


def _cap(split: bool = False) -> Mesh:
    """A dome z = -1.2 r^2 over the unit square, K x K quads of flat faces, its vertex normals the
    dome's own (smooth shading), UVs its planar projection; split: two UV islands, x < 0.5 and the
    rest, the second mirrored in u (MikkTSpace's w = -1 there)."""
    halves = ((0.0, 1.0),) if not split else ((0.0, 0.5), (0.5, 1.0))
    pos, uvs, tris = [], [], []
    for h, (x0, x1) in enumerate(halves):
        n = K // len(halves)
        a, c = np.meshgrid(np.arange(n + 1), np.arange(K + 1), indexing="ij")
        x, y = (x0 + (x1 - x0) * a / n).ravel(), (c / K).ravel()
        u = 0.02 + 0.96 * x if not split else (0.02 + 0.9 * x if h == 0 else 0.98 - 0.9 * (x - 0.5))
        base = sum(len(q) for q in pos)
        pos.append(np.stack([x, y, -1.2 * ((x - 0.5) ** 2 + (y - 0.5) ** 2)], axis=1))
        uvs.append(np.stack([u, 0.02 + 0.96 * y], axis=1))
        p0 = base + (np.arange(n)[:, None] * (K + 1) + np.arange(K)[None, :]).ravel()
        tris += [np.stack([p0, p0 + K + 1, p0 + K + 2], 1), np.stack([p0, p0 + K + 2, p0 + 1], 1)]
    pos_a = np.concatenate(pos)
    x, y = pos_a[:, 0], pos_a[:, 1]
    normals = unit_rows(np.stack([2.4 * (x - 0.5), 2.4 * (y - 0.5), np.ones_like(x)], axis=1))[0]
    return Mesh(pos_a, normals, np.concatenate(uvs), np.concatenate(tris))


def _bake(mesh: Mesh) -> np.ndarray:
    """(SIZE, SIZE, 3) vectors: each face's own normal in the interpolated MikkTSpace frame (T, B, N,
    B = w cross(N, T)), what a baker stores for a flat high-poly under a smooth-shaded low-poly, at
    each texel centre the face's UV triangle covers; (0, 0, 1) elsewhere."""
    ct = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    out = np.tile([0.0, 0.0, 1.0], (SIZE, SIZE, 1))
    j, i = np.mgrid[0:SIZE, 0:SIZE]
    u, v = (i + 0.5) / SIZE, 1 - (j + 0.5) / SIZE
    p = mesh.positions[mesh.indices]
    face_normals = unit_rows(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]))[0]
    for f, corners in enumerate(mesh.indices):
        (x0, y0), (x1, y1), (x2, y2) = mesh.uvs[corners]
        d = (y1 - y2) * (x0 - x2) + (x2 - x1) * (y0 - y2)
        b0 = ((y1 - y2) * (u - x2) + (x2 - x1) * (v - y2)) / d
        b1 = ((y2 - y0) * (u - x2) + (x0 - x2) * (v - y2)) / d
        inside = (b0 >= 0) & (b1 >= 0) & (b0 + b1 <= 1)
        bc = np.stack([b0[inside], b1[inside], 1 - b0[inside] - b1[inside]], -1)[..., None]
        n = unit_rows((mesh.normals[corners] * bc).sum(-2))[0]
        t = (ct.tangent[f] * bc).sum(-2)
        t = unit_rows(t - n * (t * n).sum(-1, keepdims=True))[0]
        b = (-1.0 if (ct.w[f] * bc[..., 0]).sum(-1).mean() < 0 else 1.0) * np.cross(n, t)
        nf = face_normals[f] * (1.0 if (face_normals[f] * n).sum(-1).mean() > 0 else -1.0)
        out[inside] = np.stack([(nf * t).sum(-1), (nf * b).sum(-1), (nf * n).sum(-1)], -1)
    return out


def _glb(tmp_path, vectors: np.ndarray, name: str, mesh: Mesh | None = None):
    png = io.BytesIO()
    Image.fromarray(np.round((vectors * 0.5 + 0.5) * 255).astype(np.uint8)).save(png, format="PNG")
    material = {"name": "m", "normal_png": png.getvalue(), "normal_scale": 1.0, "base_color": (0.8, 0.8, 0.8)}
    return write_glb(tmp_path / name, [(mesh or _cap(), 0)], [material | {"double_sided": False}])


def test_the_smoothing_baked_in_tells_the_green_channel():
    mesh = _cap()
    ct = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    v = _bake(mesh)
    got = smoothing_witness(v, mesh, ct)
    # float64 texels baked with the witness's own frame: only the nearest-texel lookup (half a texel
    # of 256 off the sample point, across a face's edge) keeps r from 1
    assert got.verdict == "opengl" and got.r_red > 0.95 and got.r_green > 0.95
    assert 0.05 < got.predicted_rms < 0.5  # measured 0.083: each face turns ~8 degrees from the next
    flipped = smoothing_witness(v * np.array([1.0, -1.0, 1.0]), mesh, ct)
    assert flipped.verdict == "directx" and flipped.r_green == pytest.approx(-got.r_green)
    flat = smoothing_witness(np.broadcast_to([0.0, 0.0, 1.0], v.shape), mesh, ct)
    assert flat.verdict == "undecided" and "does not hold" in flat.why  # a map with nothing of the mesh in it
    plane = Mesh(mesh.positions * [1, 1, 0], np.tile([0.0, 0.0, 1.0], (len(mesh.positions), 1)), mesh.uvs, mesh.indices)
    pct = corner_tangents(plane.positions, plane.normals, plane.uvs, plane.indices)
    assert "too flat" in smoothing_witness(v, plane, pct).why  # a plane has no smoothing to bake
    nan = smoothing_witness(np.full(v.shape, np.nan), mesh, ct)  # no verdict from NaN (r would be NaN)
    assert nan.verdict == "undecided" and "finite" in nan.why


def test_where_the_curl_cannot_say_the_smoothing_decides(tmp_path):
    """A hard surface baked on a smooth cage: the map is all smoothing and no detail, which the curl
    cannot read; the smoothing can, both ways round."""
    v = _bake(_cap())
    ok = check_asset(_glb(tmp_path, v, "cap.glb"))
    m = ok.materials[0]["measured"]["green"]
    assert m["ratio"] < 1.5  # measured 1.07: the curl alone is undecided
    assert m["verdict"] == "opengl" and m["witness"] == "smoothing" and m["smoothing_r_green"] > 0.9
    assert [f for f in ok.findings if f.check == "green-channel"] == []
    bad = check_asset(_glb(tmp_path, v * np.array([1.0, -1.0, 1.0]), "cap_dx.glb"))
    (f,) = [f for f in bad.findings if f.check == "green-channel"]
    assert f.severity == "error" and f.evidence["verdict"] == "directx" and f.evidence["witness"] == "smoothing"
    assert "smoothing baked into it" in f.message and "--normal-y down" in f.fix
    # its picture: the map, the green the smoothing predicts, the green the map holds (--images)
    img = f.picture().astype(float).mean(axis=2)
    first, second = SIZE + 6, 2 * SIZE + 6 + 78 + 6  # each panel padded by 6, a heatmap's bar 78 wide
    predicted, held = img[:SIZE, first : first + SIZE], img[:SIZE, second : second + SIZE]
    dots = (predicted != 40) & (held != 40)  # 40: the heatmap's uncovered grey
    assert dots.mean() > 0.5 and np.corrcoef(predicted[dots], held[dots])[0, 1] < -0.5  # inverted: DirectX


def test_the_two_witnesses_disagreeing_is_a_warning(tmp_path, monkeypatch):
    v = _bake(_cap())

    def directx_curl(vectors, cells_mask=None, min_sigma=green.MIN_SIGMA):
        return green.GreenVerdict("directx", 3.0, 1.2, 0.7, 9999, "")

    monkeypatch.setattr(asset.green, "judge", directx_curl)
    report = check_asset(_glb(tmp_path, v, "cap.glb"))
    (f,) = [f for f in report.findings if f.check == "green-channel"]
    assert f.severity == "warning" and f.evidence["witness"] == "both disagree"
    assert "reads directx" in f.message and "baked on this mesh" in f.fix


def test_the_smoothing_clears_an_island_the_curl_reads_against_the_rest(tmp_path, monkeypatch):
    """Islands whose curl reads against the whole map are undecided where the smoothing baked into
    them reads them as the rest: the dome in two UV islands, the second mirrored, baked with its
    handedness, and its curl made to read every island as DirectX."""
    mesh = _cap(split=True)
    ct = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    assert (ct.w < 0).sum() == (ct.w > 0).sum()  # one island mirrored

    def islands_read_directx(vectors, cells_mask=None, min_sigma=green.MIN_SIGMA):
        if vectors.shape[:2] == (SIZE, SIZE):  # the whole map
            return green.GreenVerdict("opengl", 5.0, 0.6, 1.3, int(cells_mask.sum()), "")
        return green.GreenVerdict("directx", 3.0, 1.2, 0.7, int(cells_mask.sum()), "")

    monkeypatch.setattr(asset.green, "judge", islands_read_directx)
    baked = _bake(mesh)
    report = check_asset(_glb(tmp_path, baked, "split.glb", mesh))
    m = report.materials[0]["measured"]["green"]
    assert m["verdict"] == "opengl" and m["islands_judged"] == 2 and m["islands_directx"] == 0
    assert [f for f in report.findings if f.check == "green-channel"] == []
    # a map with none of the mesh's smoothing in it cannot clear them: the mirrored island is a
    # warning (baked without its handedness), the unmirrored one a note
    flat = np.tile([0.0, 0.0, 1.0], (SIZE, SIZE, 1))
    found = check_asset(_glb(tmp_path, flat, "split_flat.glb", mesh)).findings
    islands = {f.evidence["mirrored"]: f.severity for f in found if "islands_off" in f.evidence}
    assert islands == {True: "warning", False: "info"}
