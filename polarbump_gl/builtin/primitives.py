"""Procedural geometry and normal maps: the meshes of the built-in scenes, the bump and hemisphere
maps, and the normal-tangent validation scene (scripts/make_assets.py writes them to files).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from PIL import Image

from polarbump_gl import vectors
from polarbump_gl.resources import data_dir
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh, merge
from polarbump_gl.scene.scene import Scene

ASSETS_DIR = data_dir("assets", "default.obj")


def _grid_faces(n_u: int, n_v: int) -> np.ndarray:
    """Two CCW triangles per cell of a (n_u+1) x (n_v+1) vertex grid indexed [j * (n_u+1) + i]."""
    i, j = np.meshgrid(np.arange(n_u), np.arange(n_v))
    a = (j * (n_u + 1) + i).ravel()
    b, c, d = a + 1, a + n_u + 1, a + n_u + 2
    return np.concatenate([np.column_stack([a, b, d]), np.column_stack([a, d, c])])


def uv_sphere(radius=1.0, n_lon=96, n_lat=48, centre=(0.0, 0.0, 0.0), uv_repeat=(1.0, 1.0), name="uv_sphere") -> Mesh:
    """A UV sphere around +Y: u grows with beta = atan2(x, z), v grows with y.

    The seam (beta = +-pi, direction -Z) has duplicated vertices; the zero-area halves of
    the pole cells are left out.
    """
    u = np.linspace(0.0, 1.0, n_lon + 1)
    v = np.linspace(0.0, 1.0, n_lat + 1)
    uu, vv = np.meshgrid(u, v)
    beta, alpha = -np.pi + 2 * np.pi * uu, -np.pi / 2 + np.pi * vv
    n = np.stack([np.cos(alpha) * np.sin(beta), np.sin(alpha), np.cos(alpha) * np.cos(beta)], -1)
    n = n.reshape(-1, 3)
    faces = _grid_faces(n_lon, n_lat)
    row = faces // (n_lon + 1)
    bottom, top = row.min(axis=1) == 0, row.max(axis=1) == n_lat
    pole_degenerate = (bottom & (np.sum(row == 0, axis=1) == 2)) | (top & (np.sum(row == n_lat, axis=1) == 2))
    faces = faces[~pole_degenerate]
    uvs = np.column_stack([uu.ravel() * uv_repeat[0], vv.ravel() * uv_repeat[1]])
    return Mesh(n * radius + np.asarray(centre), n, uvs, faces, None, name)


def torus(
    major=0.8, minor=0.3, n_major=96, n_minor=48, centre=(0.0, 0.0, 0.0), uv_repeat=(1.0, 1.0), name="torus"
) -> Mesh:
    """A torus around +Y: u runs along the big circle, v around the tube."""
    u = np.linspace(0.0, 1.0, n_major + 1)
    v = np.linspace(0.0, 1.0, n_minor + 1)
    uu, vv = np.meshgrid(u, v)
    phi, theta = 2 * np.pi * uu, 2 * np.pi * vv
    ring = np.stack([np.sin(phi), np.zeros_like(phi), np.cos(phi)], -1)
    nrm = ring * np.cos(theta)[..., None] + np.array([0.0, 1.0, 0.0]) * np.sin(theta)[..., None]
    pos = ring * major + nrm * minor
    uvs = np.column_stack([uu.ravel() * uv_repeat[0], vv.ravel() * uv_repeat[1]])
    faces = _grid_faces(n_major, n_minor)
    return Mesh(pos.reshape(-1, 3) + np.asarray(centre), nrm.reshape(-1, 3), uvs, faces, None, name)


def plane(size=2.0, n=8, uv_repeat=(1.0, 1.0), name="plane") -> Mesh:
    """A square in z = 0 facing +Z: u along +X, v along +Y."""
    s = np.linspace(0.0, 1.0, n + 1)
    uu, vv = np.meshgrid(s, s)
    pos = np.column_stack([(uu.ravel() - 0.5) * size, (vv.ravel() - 0.5) * size, np.zeros(uu.size)])
    nrm = np.tile([0.0, 0.0, 1.0], (uu.size, 1))
    uvs = np.column_stack([uu.ravel() * uv_repeat[0], vv.ravel() * uv_repeat[1]])
    return Mesh(pos, nrm, uvs, _grid_faces(n, n), None, name)


def dense_sphere(min_triangles: int = 200_000, uv_repeat=(8.0, 4.0), name="dense-sphere") -> Mesh:
    """The benchmark's dense mesh: a UV sphere around +Y with at least `min_triangles`
    triangles (n_lon = 2 n_lat), built in memory when needed rather than committed.

    Around +Y the polar frame equals the UV tangent frame, so this is the paper's best case:
    what remains between polar variants and tbn is numerics, tables and interpolation.
    """
    n_lat = int(np.ceil(np.sqrt(min_triangles / 4.0))) + 1
    while 2 * (2 * n_lat) * n_lat - 2 * (2 * n_lat) < min_triangles:  # the pole rows lose a half each
        n_lat += 1
    return uv_sphere(1.0, 2 * n_lat, n_lat, uv_repeat=uv_repeat, name=name)


def rotation(axis, degrees: float) -> np.ndarray:
    """4x4 rotation about `axis` (right-handed)."""
    m = np.eye(4)
    m[:3, :3] = vectors.rotation(axis, degrees)
    return m


def translation(offset) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = offset
    return m


def bump_normals(size=256, bumps=4, radius=0.42) -> np.ndarray:
    """(size, size, 3) float64 unit normals of a grid of hemispherical bumps, row 0 = top.

    Each cell holds one hemisphere of `radius` cells; x = +u (right), y = +v (image up).
    """
    c = (np.arange(size) + 0.5) / size * bumps
    fx = c % 1.0 - 0.5
    fy = -(c % 1.0 - 0.5)  # image rows run downward, +v runs up
    x, y = np.meshgrid(fx, fy)
    r2 = (x * x + y * y) / radius**2
    inside = r2 < 1.0
    z = np.sqrt(np.clip(1.0 - r2, 0.0, 1.0))
    n = np.stack([np.where(inside, x / radius, 0.0), np.where(inside, y / radius, 0.0), np.where(inside, z, 1.0)], -1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def bump_heights(size=128, bumps=4, radius=0.42) -> np.ndarray:
    """(size, size) heights in [0, 1] of the same grid of hemispherical bumps as bump_normals."""
    c = (np.arange(size) + 0.5) / size * bumps
    x, y = np.meshgrid(c % 1.0 - 0.5, -(c % 1.0 - 0.5))
    return np.sqrt(np.clip(1.0 - (x * x + y * y) / radius**2, 0.0, 1.0))


def encode_normals_8bit(n: np.ndarray) -> Image.Image:
    t = np.clip(np.rint((n + 1.0) * 0.5 * 255.0), 0, 255).astype(np.uint8)
    return Image.fromarray(t, "RGB")


def default_meshes() -> list[Mesh]:
    sphere = uv_sphere(1.0, 96, 48, centre=(-1.15, 0.0, 0.0), uv_repeat=(6.0, 3.0), name="sphere")
    ring = torus(0.75, 0.3, 96, 48, uv_repeat=(8.0, 2.0), name="torus")
    ring = ring.transformed(translation((1.25, 0.0, 0.0)) @ rotation((1.0, 0.0, 0.0), 55.0))
    ring.name = "torus"
    return [sphere, ring]


# -- the normal-tangent validation scene -------------------------------------------------
# Rows of flat quads carrying a hemisphere normal map, each beside real hemisphere geometry
# (a dome on a plain square) under the same light. Row 0 turns the quads' UV islands by 0, 90,
# 180 and 270 degrees; row 1 mirrors them in u first. A bump is round and centred, so with the
# right tangent frame every quad must look like the dome beside it (docs/conventions.md).
VALIDATION_RADIUS = 0.42  # bump radius, in quad widths (and texture widths)
VALIDATION_VARIANTS = [
    (f"{'mirror-' if mirror else ''}rot{deg}", deg, mirror) for mirror in (False, True) for deg in (0, 90, 180, 270)
]
_PAIR_GAP, _COLUMN, _ROW = 1.1, 2.5, 1.3  # quad -> dome centre; pair -> pair; row -> row


def hemisphere_normals(size: int = 128, radius: float = VALIDATION_RADIUS) -> np.ndarray:
    """One centred hemispherical bump filling the texture: (size, size, 3), row 0 = top."""
    return bump_normals(size, 1, radius)


def island_uvs(st: np.ndarray, degrees: int, mirror: bool) -> np.ndarray:
    """Quad-local (s, t) in [0, 1]^2 -> UVs of an island mirrored in u, then turned about its centre."""
    p = st - 0.5
    if mirror:
        p = p * np.array([-1.0, 1.0])
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return p @ np.array([[c, s], [-s, c]]) + 0.5  # row vectors: p' = R p


def dome(radius: float, n_lon: int = 64, n_lat: int = 24, centre=(0.0, 0.0, 0.0), name: str = "dome") -> Mesh:
    """A hemisphere z >= 0 around +Z with exact normals; UVs are the planar (x, y) footprint."""
    lon = np.linspace(0.0, 2 * np.pi, n_lon + 1)
    lat = np.linspace(0.0, np.pi / 2, n_lat + 1)  # 0 at the rim, pi/2 at the top
    ll, aa = np.meshgrid(lon, lat)
    n = np.stack([np.cos(aa) * np.cos(ll), np.cos(aa) * np.sin(ll), np.sin(aa)], -1).reshape(-1, 3)
    faces = _grid_faces(n_lon, n_lat)
    row = faces // (n_lon + 1)
    faces = faces[~(np.sum(row == n_lat, axis=1) == 2)]  # the zero-area halves at the top
    uvs = n[:, :2] * radius + 0.5
    return Mesh(n * radius + np.asarray(centre), n, uvs, faces, None, name)


@dataclass
class ValidationLayout:
    """Where things are: per cell its variant, quad centre and dome centre; per face its cell
    (-1 for none) and what it is (0 = normal-mapped quad, 1 = dome, 2 = the dome's base)."""

    variants: list
    quad_centres: np.ndarray
    dome_centres: np.ndarray
    face_cell: np.ndarray
    face_kind: np.ndarray


def validation_meshes() -> tuple[Mesh, ValidationLayout]:
    """One mesh: material 0 on the quads, material 1 (no normal map) on the domes and bases."""
    parts, cells, kinds, quads, domes = [], [], [], [], []
    for k, (name, deg, mirror) in enumerate(VALIDATION_VARIANTS):
        row, col = divmod(k, 4)
        qc = np.array([(col - 1.5) * _COLUMN - _PAIR_GAP / 2, (0.5 - row) * _ROW, 0.0])
        dc = qc + np.array([_PAIR_GAP, 0.0, 0.0])
        quad = plane(1.0, 1, name=f"quad-{name}").transformed(translation(qc))
        quad.uvs = island_uvs(quad.uvs, deg, mirror)
        base = plane(1.0, 1, name=f"base-{name}").transformed(translation(dc))
        cap = dome(VALIDATION_RADIUS, centre=dc, name=f"dome-{name}")
        cap.uvs = cap.uvs - dc[:2]
        for mesh, kind in ((quad, 0), (cap, 1), (base, 2)):
            mesh.face_materials = np.full(len(mesh.indices), 0 if kind == 0 else 1, np.int64)
            parts.append((kind, mesh))
            cells.append(np.full(len(mesh.indices), k))
            kinds.append(np.full(len(mesh.indices), kind))
        quads.append(qc)
        domes.append(dc)
    order = sorted(range(len(parts)), key=lambda i: parts[i][0] != 0)  # material 0 first: two runs
    mesh = merge([parts[i][1] for i in order], "validation")
    layout = ValidationLayout(
        [v[0] for v in VALIDATION_VARIANTS],
        np.array(quads),
        np.array(domes),
        np.concatenate([cells[i] for i in order]),
        np.concatenate([kinds[i] for i in order]),
    )
    return mesh, layout


VALIDATION_LIGHT = (0.45, 0.35, 0.82)  # upper right, in front: a bump lit as a dent shows at once


def validation_scene(normal_size: int = 128):
    """The validation Scene (float32 normal map in memory, so no 8-bit rounding) and its layout."""
    mesh, layout = validation_meshes()
    bumpy = Material(normal_map=hemisphere_normals(normal_size).astype(np.float32), name="hemisphere-map")
    plain = Material(name="plain")
    camera = Camera(np.array([0.0, -2.0, 15.0]), np.zeros(3), np.array([0.0, 1.0, 0.0]), 11.0)
    scene = Scene(mesh, bumpy, Light(np.array(VALIDATION_LIGHT)), camera, "validation", extra_materials=(plain,))
    return scene, layout
