"""Khronos' NormalTangentMirrorTest, checked the way its author meant it to be:

    python render.py validate --mirror-model [PATH/NormalTangentMirrorTest.gltf]

In every row of the model the three normal-mapped cells ("Normal", "V Mirror", "U Mirror")
must shade like the row's real-geometry cell, a smooth-shaded sphere cap, when the tangent
frames are the ones the map was baked against. The camera looks straight at the panels from
far away (nearly orthographic) and the material is diffuse only, so a cell's shading depends on
its normals alone, not on where it sits; each normal-mapped cell is then compared with its
row's geometry cell at the same offsets from the cell centres, read bilinearly from the GL frame
in 8-bit sRGB levels. The model (CC BY 4.0) is in the checkout's assets/third_party/, not in the
wheel: elsewhere, give the path of a copy (KhronosGroup/glTF-Sample-Models, 2.0/).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.reference.shading import texture_bilinear
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.scene import Scene

CHECKOUT_COPY = (
    Path(__file__).resolve().parents[2] / "assets/third_party/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf"
)
SIZE = (960, 800)
RADIUS = 0.085  # model units: inside every cell's sphere (radius ~0.098), off its silhouette
CELL_SIDE = 0.3  # the normal-mapped cells are 0.3 x 0.3 quads
ROWS, MAPPED_PER_ROW = 10, 3  # 2 panels x 5 rows; Normal, V Mirror, U Mirror
# Pass marks, 8-bit levels. Measured on llvmpipe for every method that reads the UV frame: worst
# cell mean 1.24, worst point 4.3. The geometry cell is a smooth-shaded 161-vertex cap and the map
# holds 8-bit normals, so the two never agree exactly; a wrong frame is 25 to 45 levels off.
MEAN_PASS, MAX_PASS = 2.0, 8.0


@dataclass
class CellFigures:
    method: str
    worst_mean: float  # the largest per-cell mean difference from the row's geometry cell, levels
    worst_point: float  # the largest difference at any sample
    mean: float  # over every sample of every cell
    cells: int

    @property
    def passed(self) -> bool:
        return self.worst_mean <= MEAN_PASS and self.worst_point <= MAX_PASS


@lru_cache(maxsize=4)
def model_scene(path: Path = CHECKOUT_COPY, file_tangents: bool = True) -> Scene:
    """The model in the check's view and light, diffuse only; with file_tangents=False its
    TANGENT is dropped, so the renderer's MikkTSpace tangents are drawn. Cached: a caller
    changes a copy (Scene.with_), never the scene itself."""
    if not Path(path).exists():
        raise InputError(path, "not found: give the path of NormalTangentMirrorTest.gltf (glTF-Sample-Models 2.0)")
    base = scene_from_file(path)
    m = base.mesh
    mesh = m if file_tangents else Mesh(m.positions, m.normals, m.uvs, m.indices, None, "generated")
    return base.with_(
        mesh=mesh,
        camera=Camera(eye=np.array([0.0, 0.0, 60.0]), target=np.zeros(3), fov_y=2.6),
        light=Light(direction=np.array([-0.5, 0.6, 1.0])),  # off every axis, so a flipped frame shows
        material=replace(base.material, ks=0.0),
    )


def mapped_cells(mesh: Mesh) -> np.ndarray:
    """(30, 2) xy centres of the normal-mapped cells: the quads of side CELL_SIDE."""
    p = mesh.positions[mesh.indices]
    lo, hi = p[:, :, :2].min(axis=1), p[:, :, :2].max(axis=1)
    square = np.all(np.abs(hi - lo - CELL_SIDE) < 0.01, axis=1)
    return np.unique(np.round((lo[square] + hi[square]) / 2, 4), axis=0)


def geometry_cells(mesh: Mesh) -> np.ndarray:
    """(10, 2) xy centres of the sphere caps (the only geometry more than 0.02 off the panel)."""
    cap = mesh.positions[mesh.positions[:, 2] > 0.02, :2]
    keys = np.round(cap / 0.4)  # rows are 0.4 apart, the two caps of a row 1.6 apart
    centres = []
    for k in np.unique(keys, axis=0):
        c = cap[(keys == k).all(axis=1)]
        centres.append((c.min(axis=0) + c.max(axis=0)) / 2)
    return np.array(centres).reshape(-1, 2)


def _rows(mesh: Mesh, path) -> list[tuple[np.ndarray, np.ndarray]]:
    """[(geometry cell centre, its row's mapped cell centres)], checked to be the model's layout."""
    mapped, rows = mapped_cells(mesh), []
    for g in geometry_cells(mesh):
        near = (np.abs(mapped[:, 1] - g[1]) < 0.05) & (mapped[:, 0] > g[0]) & (mapped[:, 0] < g[0] + 1.2)
        rows.append((g, mapped[near]))
    if len(rows) != ROWS or any(len(r) != MAPPED_PER_ROW for _, r in rows):
        raise InputError(path, "is not laid out as NormalTangentMirrorTest (10 rows of a sphere and 3 mapped cells)")
    return rows


def check(path: Path) -> None:
    """An InputError now, before any other work, when `path` is missing or not the model."""
    _rows(model_scene(path).mesh, path)


def _frame_uv(scene: Scene, xy: np.ndarray) -> np.ndarray:
    """Model xy on the panel plane (z = 0) -> the frame's coordinates as a texture's: (0, 0) the
    bottom-left corner, pixel centres where GL puts texel centres, so shading.texture_bilinear
    reads the frame (row 0 = top) as it reads a map."""
    view_proj = scene.camera.view_projection(SIZE[0] / SIZE[1], scene.mesh.bounds)
    clip = np.column_stack([xy, np.zeros(len(xy)), np.ones(len(xy))]) @ view_proj.T
    return (clip[:, :2] / clip[:, 3:] + 1.0) / 2.0


def _offsets() -> np.ndarray:
    r, a = np.meshgrid(np.linspace(0.0, RADIUS, 12), np.linspace(0.0, 2 * np.pi, 48, endpoint=False))
    return np.column_stack([(r * np.cos(a)).ravel(), (r * np.sin(a)).ravel()])


def cell_errors(renderer, scene: Scene, method, path=CHECKOUT_COPY) -> np.ndarray:
    """(30, 2): per normal-mapped cell, the mean and max difference from its row's geometry
    cell at the same offsets, in 8-bit sRGB levels (largest channel)."""
    f = renderer.render(scene, method, SIZE)
    img = to_srgb8(f.color, f.mask).astype(np.float64)
    d, out = _offsets(), []
    for g, row in _rows(scene.mesh, path):
        ref = texture_bilinear(img, _frame_uv(scene, g + d))
        for c in row:
            e = np.abs(texture_bilinear(img, _frame_uv(scene, c + d)) - ref).max(axis=1)
            out.append((e.mean(), e.max()))
    return np.array(out)


def measure(renderer, methods, path: Path = CHECKOUT_COPY, file_tangents: bool = True) -> list[CellFigures]:
    scene = model_scene(path, file_tangents)
    out = []
    for m in methods:
        err = cell_errors(renderer, scene, m, path)
        out.append(
            CellFigures(m.name, float(err[:, 0].max()), float(err[:, 1].max()), float(err[:, 0].mean()), len(err))
        )
    return out


def table(figures: list[CellFigures], tangents: str) -> str:
    lines = [
        "| method | worst cell, mean | worst point | mean | passes |",
        "| --- | ---: | ---: | ---: | --- |",
    ]
    for f in figures:
        mark = "yes" if f.passed else "**no**"
        lines.append(f"| {f.method} | {f.worst_mean:.2f} | {f.worst_point:.1f} | {f.mean:.2f} | {mark} |")
    lines.append("")
    lines.append(
        f"NormalTangentMirrorTest, {tangents}: each of the 30 normal-mapped cells against its row's "
        f"real sphere, 8-bit sRGB levels over the cell interior (r < {RADIUS} of the sphere's ~0.098); "
        f"passes: worst cell mean <= {MEAN_PASS} and worst point <= {MAX_PASS}."
    )
    return "\n".join(lines)
