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


def _cap() -> Mesh:
    """A dome z = -1.2 r^2 over the unit square, K x K quads of flat faces, its vertex normals the
    dome's own (smooth shading), UVs its planar projection."""
    a, c = np.meshgrid(np.arange(K + 1), np.arange(K + 1), indexing="ij")
    x, y = (a / K).ravel(), (c / K).ravel()
    pos = np.stack([x, y, -1.2 * ((x - 0.5) ** 2 + (y - 0.5) ** 2)], axis=1)
    normals = unit_rows(np.stack([2.4 * (x - 0.5), 2.4 * (y - 0.5), np.ones_like(x)], axis=1))[0]
    p0 = (np.arange(K)[:, None] * (K + 1) + np.arange(K)[None, :]).ravel()
    tris = np.concatenate([np.stack([p0, p0 + K + 1, p0 + K + 2], 1), np.stack([p0, p0 + K + 2, p0 + 1], 1)])
    return Mesh(pos, normals, 0.02 + 0.96 * np.stack([x, y], axis=1), tris)


def _bake(mesh: Mesh) -> np.ndarray:
    """(SIZE, SIZE, 3) vectors: each face's own normal in the interpolated MikkTSpace frame (T, B, N),
    what a baker stores for a flat high-poly under a smooth-shaded low-poly; (0, 0, 1) off the mesh."""
    ct = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    j, i = np.mgrid[0:SIZE, 0:SIZE]
    x, y = ((i + 0.5) / SIZE - 0.02) / 0.96, ((1 - (j + 0.5) / SIZE) - 0.02) / 0.96
    inside = (x >= 0) & (x < 1) & (y >= 0) & (y < 1)
    a, c = np.clip((x * K).astype(int), 0, K - 1), np.clip((y * K).astype(int), 0, K - 1)
    fx, fy = x * K - a, y * K - c
    upper = fy > fx  # the quad's second triangle (p0, p0 + K + 2, p0 + 1)
    face = a * K + c + upper * K * K
    bc = np.where(
        upper[..., None],
        np.stack([1 - fy, fx, fy - fx], -1),
        np.stack([1 - fx, fx - fy, fy], -1),
    )[..., None]
    corners = mesh.indices[face]
    n = unit_rows((mesh.normals[corners] * bc).sum(-2))[0]
    t = (ct.tangent[face] * bc).sum(-2)
    t = unit_rows(t - n * (t * n).sum(-1, keepdims=True))[0]
    b = np.where((ct.w[face] * bc[..., 0]).sum(-1) < 0, -1.0, 1.0)[..., None] * np.cross(n, t)
    p = mesh.positions[mesh.indices]
    nf = unit_rows(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]))[0][face]
    baked = np.stack([(nf * t).sum(-1), (nf * b).sum(-1), (nf * n).sum(-1)], -1)
    return np.where(inside[..., None], baked, np.array([0.0, 0.0, 1.0]))


def _glb(tmp_path, vectors: np.ndarray, name: str):
    png = io.BytesIO()
    Image.fromarray(np.round((vectors * 0.5 + 0.5) * 255).astype(np.uint8)).save(png, format="PNG")
    material = {"name": "m", "normal_png": png.getvalue(), "normal_scale": 1.0, "base_color": (0.8, 0.8, 0.8)}
    return write_glb(tmp_path / name, [(_cap(), 0)], [material | {"double_sided": False}])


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
