"""The meshes whose MikkTSpace tangents are held as goldens (tests/goldens/mikktspace/), each
chosen for one thing the reference does (tests/make_mikk_goldens.py writes them)."""

from __future__ import annotations

import zlib
from pathlib import Path

import numpy as np

from polarbump_gl.builtin import primitives as assets
from polarbump_gl.builtin import scenes
from polarbump_gl.formats.loader import load_mesh_file
from polarbump_gl.scene.mesh import Mesh, smooth_normals

GOLDEN_DIR = Path(__file__).parent / "goldens" / "mikktspace"


def _grid(nx: int, ny: int, size=(2.0, 2.0)):
    """(positions on z = 0 centred, faces) of an nx x ny cell grid, vertex [j * (nx+1) + i]."""
    x, y = np.meshgrid(np.linspace(-size[0] / 2, size[0] / 2, nx + 1), np.linspace(-size[1] / 2, size[1] / 2, ny + 1))
    pos = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    return pos, assets._grid_faces(nx, ny)


def u_seam() -> Mesh:
    """A tube whose seam vertices are duplicated with u = 0 and u = 2 (two whole tiles apart);
    v bends with u (v = h + 0.8 a (1 - a)), so the faces either side of the seam differ."""
    n_lon, n_h = 16, 4
    u, h = np.meshgrid(np.linspace(0.0, 1.0, n_lon + 1), np.linspace(-0.5, 0.5, n_h + 1))
    ang = 2 * np.pi * u.ravel()
    nrm = np.column_stack([np.sin(ang), np.zeros(ang.size), np.cos(ang)])
    pos = nrm + np.column_stack([np.zeros(ang.size), h.ravel(), np.zeros(ang.size)])
    pos[u.ravel() == 1.0] = pos[u.ravel() == 0.0]  # the seam's copies at exactly one position
    nrm[u.ravel() == 1.0] = nrm[u.ravel() == 0.0]
    uvs = np.column_stack([2.0 * u.ravel(), h.ravel() + 0.5 + 0.8 * u.ravel() * (1.0 - u.ravel())])
    return Mesh(pos, nrm, uvs, assets._grid_faces(n_lon, n_h), None, "u-seam")


def mirror_line() -> Mesh:
    """A plane whose middle column of vertices is shared by two UV islands mirrored in u."""
    pos, faces = _grid(4, 2)
    uvs = np.column_stack([np.abs(pos[:, 0]), pos[:, 1] * 0.5 + 0.5])
    return Mesh(pos, np.tile([0.0, 0.0, 1.0], (len(pos), 1)), uvs, faces, None, "mirror-line")


def smooth_cube() -> Mesh:
    """A cube with four vertices per face, per-face UVs (0..1 on each) and smooth (corner)
    normals: corners of faces that share no edge coincide in position, normal and UV."""
    pos, uvs, faces = [], [], []
    quad_uv = [(0, 0), (1, 0), (1, 1), (0, 1)]
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            a, b = np.roll(np.eye(3), 1, axis=0)[axis], np.roll(np.eye(3), 2, axis=0)[axis]
            if sign < 0:
                a, b = b, a
            base = len(pos)
            for cu, cv in quad_uv:
                pos.append(n + (2 * cu - 1) * a + (2 * cv - 1) * b)
                uvs.append((cu, cv))
            faces += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    pos = np.array(pos)
    return Mesh(pos, pos / np.linalg.norm(pos, axis=1, keepdims=True), uvs, faces, None, "smooth-cube")


def degenerate_uvs() -> Mesh:
    """A grid with a zero-area UV triangle, a collapsed-UV cell, a collinear-UV row, a fully
    collapsed island and a triangle with two corners at one position."""
    pos, faces = _grid(4, 4)
    uvs = pos[:, :2] * 0.5 + 0.5
    uvs[6] = uvs[7]  # one collapsed edge: two zero-area UV triangles beside it
    uvs[[12, 13, 17, 18]] = uvs[12]  # a collapsed cell
    uvs[20:25, 1] = uvs[15:20, 1]  # the top row's v equals the row below: zero-area strip
    island = len(pos)
    pos = np.vstack([pos, [[2.0, 0, 0], [3.0, 0, 0], [2.0, 1.0, 0], [3.0, 1.0, 0]]])
    uvs = np.vstack([uvs, np.full((4, 2), 0.25)])
    faces = np.vstack([faces, [[island, island + 1, island + 3], [island, island + 3, island + 2]]])
    sliver = len(pos)  # a position-degenerate triangle welded to the grid's corner vertex 0
    pos = np.vstack([pos, pos[[0, 1]]])
    uvs = np.vstack([uvs, uvs[[0, 1]]])
    faces = np.vstack([faces, [[sliver, sliver, sliver + 1]]])
    nrm = np.tile([0.0, 0.0, 1.0], (len(pos), 1))
    return Mesh(pos, nrm, uvs, faces, None, "degenerate-uvs")


def warped_grid() -> Mesh:
    """A bumpy grid with smooth normals and a non-affine UV map: projection matters."""
    pos, faces = _grid(6, 5, (3.0, 2.5))
    pos[:, 2] = 0.5 * np.sin(2.1 * pos[:, 0]) * np.cos(1.7 * pos[:, 1])
    uvs = np.column_stack([pos[:, 0] + 0.5 * pos[:, 1] ** 2, pos[:, 1] + 0.25 * np.sin(3.0 * pos[:, 0])])
    return Mesh(pos, smooth_normals(pos, faces), uvs, faces, None, "warped-grid")


def non_manifold() -> Mesh:
    """Four triangles on one edge (a fin), two of them wound the other way, and a zero-UV-area
    triangle between a fin and a plain face: the reference's pairing order and its rule for
    "group with any" triangles."""
    pos = [[0, 0, 0], [0, 1, 0], [1, 0.5, 0], [-1, 0.5, 0], [0, 0.5, 1], [0, 0.5, -1], [1, -0.5, 0], [0.5, -1, 0.5]]
    uvs = [[0, 0], [0, 1], [1, 0.5], [-1, 0.5], [0.5, 0.5], [0.3, 0.7], [1, -0.5], [1, -0.5]]
    faces = [[0, 1, 2], [1, 0, 3], [0, 1, 4], [1, 0, 5], [0, 2, 6], [0, 6, 7]]
    pos = np.array(pos, float)
    return Mesh(pos, smooth_normals(pos, np.array(faces)), uvs, faces, None, "non-manifold")


BARREL = GOLDEN_DIR / "barrel_mesh.npz"  # third-party geometry, see SOURCE.md beside it


def extract_mesh(path: Path, out: Path) -> None:
    """Keep a file's triangles (as our loader reads them: node transforms applied, v up) and its
    own TANGENT, float32 as the file stores them."""
    m = load_mesh_file(path).mesh
    f32 = {k: getattr(m, k).astype(np.float32) for k in ("positions", "normals", "uvs", "tangents")}
    np.savez_compressed(out, indices=m.indices.astype(np.int32), **f32)


def barrel(with_file_tangents: bool = False) -> Mesh:
    """The Barrel (webgltf sample models, CC BY 4.0): Blender's glTF exporter baked its TANGENT."""
    d = np.load(BARREL)
    tan = d["tangents"] if with_file_tangents else None
    return Mesh(d["positions"], d["normals"], d["uvs"], d["indices"], tan, "barrel")


MIRROR_TEST = Path(__file__).parent.parent / "assets/third_party/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf"


def mirror_test(with_file_tangents: bool = False) -> Mesh:
    """Khronos' NormalTangentMirrorTest (CC BY 4.0, assets/third_party/): Blender's exporter baked
    its TANGENT; its cells mirror the normal map in u and in v, so half its frames have w = -1."""
    m = load_mesh_file(MIRROR_TEST).mesh
    return Mesh(m.positions, m.normals, m.uvs, m.indices, m.tangents if with_file_tangents else None, "mirror-test")


MESHES = {
    "builtin-default": lambda: load_mesh_file(scenes.DEFAULT_MESH).mesh,
    "builtin-sphere-pole": lambda: scenes._sphere().transformed(assets.rotation((1.0, 0.0, 0.0), 90.0)),
    "builtin-plane": lambda: assets.plane(2.0, 8, uv_repeat=(2.0, 2.0)),
    "builtin-torus": lambda: assets.torus(0.8, 0.32, 96, 48, uv_repeat=(8.0, 2.0)),
    "builtin-mirrored": scenes._mirrored,
    "pole": lambda: assets.uv_sphere(1.0, 32, 16, uv_repeat=(4.0, 2.0), name="pole"),
    "u-seam": u_seam,
    "mirror-line": mirror_line,
    "smooth-cube": smooth_cube,
    "degenerate-uvs": degenerate_uvs,
    "warped-grid": warped_grid,
    "non-manifold": non_manifold,
    "third-party-barrel": barrel,
    "third-party-mirror-test": mirror_test,
}


def corner_inputs(mesh: Mesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per corner float32 position, unit normal and UV: what the reference is given."""
    c = mesh.indices.reshape(-1)
    nrm = mesh.normals / np.linalg.norm(mesh.normals, axis=1, keepdims=True)
    return (mesh.positions[c].astype(np.float32), nrm[c].astype(np.float32), mesh.uvs[c].astype(np.float32))


def inputs_crc(mesh: Mesh) -> int:
    """A checksum of the corner inputs: a golden made from other geometry is stale."""
    return zlib.crc32(b"".join(a.tobytes() for a in corner_inputs(mesh)))
