"""Khronos' NormalTangentMirrorTest, checked the way its author meant it to be
(assets/third_party/NormalTangentMirrorTest/SOURCE.md): in every row, the three normal-mapped
cells ("Normal", "V Mirror", "U Mirror") shade like the row's real-geometry cell, when the
tangent frames are the ones the map was baked against.

The camera looks straight at the panels from far away (nearly orthographic) and the material is
diffuse only, so a cell's shading depends on its normals alone, not on where it sits; each
normal-mapped cell is then compared with its row's geometry cell at the same offsets from the
cell centres, read bilinearly from the GL frame (8-bit sRGB levels)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from polarbump_gl.formats.image import to_srgb8
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.mesh import Mesh

from . import third_party

pytestmark = pytest.mark.gl

SIZE = (960, 800)
RADIUS = 0.085  # model units: inside every cell's sphere (radius ~0.098), off its silhouette
CELL_SIDE = 0.3  # the normal-mapped cells are 0.3 x 0.3 quads
# Methods that read the mesh's UV frame (a tangent or twist attribute, or UV derivatives); the
# others (the paper's eq. 5 family about a fixed axis, fetch, flat) do not, and so cannot match
# a map baked against MikkTSpace tangents.
UV_FRAME = ("tbn", "tbn-world", "tbn-vertex", "tbn-deriv", "polar-twist", "polar-world", "polar-world-lean")
NO_UV_FRAME = tuple(m for m in METHODS if m not in UV_FRAME)


def _scene(file_tangents: bool = True):
    base = third_party.scene("NormalTangentMirrorTest")
    m = base.mesh
    mesh = m if file_tangents else Mesh(m.positions, m.normals, m.uvs, m.indices, None, "generated")
    return base.with_(
        mesh=mesh,
        camera=Camera(eye=np.array([0.0, 0.0, 60.0]), target=np.zeros(3), fov_y=2.6),
        light=Light(direction=np.array([-0.5, 0.6, 1.0])),  # off every axis, so a flipped frame shows
        material=replace(base.material, ks=0.0),
    )


def _mapped_cells(mesh: Mesh) -> np.ndarray:
    """(30, 2) xy centres of the normal-mapped cells: the quads of side CELL_SIDE."""
    p = mesh.positions[mesh.indices]
    lo, hi = p[:, :, :2].min(axis=1), p[:, :, :2].max(axis=1)
    square = np.all(np.abs(hi - lo - CELL_SIDE) < 0.01, axis=1)
    return np.unique(np.round((lo[square] + hi[square]) / 2, 4), axis=0)


def _geometry_cells(mesh: Mesh) -> np.ndarray:
    """(10, 2) xy centres of the sphere caps (the only geometry more than 0.02 off the panel)."""
    cap = mesh.positions[mesh.positions[:, 2] > 0.02, :2]
    keys = np.round(cap / 0.4)  # rows are 0.4 apart, the two caps of a row 1.6 apart
    return np.array([(lambda c: (c.min(0) + c.max(0)) / 2)(cap[(keys == k).all(1)]) for k in np.unique(keys, axis=0)])


def _to_pixel(scene, xy: np.ndarray) -> np.ndarray:
    """Model xy on the panel plane (z = 0) -> (x, y) pixel coordinates, row 0 = top."""
    clip = (
        np.column_stack([xy, np.zeros(len(xy)), np.ones(len(xy))])
        @ scene.camera.view_projection(SIZE[0] / SIZE[1], scene.mesh.bounds).T
    )
    ndc = clip[:, :2] / clip[:, 3:]
    return np.column_stack([(ndc[:, 0] + 1) / 2 * SIZE[0] - 0.5, (1 - ndc[:, 1]) / 2 * SIZE[1] - 0.5])


def _bilinear(img: np.ndarray, xy: np.ndarray) -> np.ndarray:
    x0, y0 = np.floor(xy[:, 0]).astype(int), np.floor(xy[:, 1]).astype(int)
    fx, fy = (xy[:, 0] - x0)[:, None], (xy[:, 1] - y0)[:, None]
    top = img[y0, x0] * (1 - fx) + img[y0, x0 + 1] * fx
    bottom = img[y0 + 1, x0] * (1 - fx) + img[y0 + 1, x0 + 1] * fx
    return top * (1 - fy) + bottom * fy


def _offsets() -> np.ndarray:
    r, a = np.meshgrid(np.linspace(0.0, RADIUS, 12), np.linspace(0.0, 2 * np.pi, 48, endpoint=False))
    return np.column_stack([(r * np.cos(a)).ravel(), (r * np.sin(a)).ravel()])


def cell_errors(renderer, scene, method: str) -> np.ndarray:
    """(30, 2): per normal-mapped cell, the mean and max difference from its row's geometry
    cell, in 8-bit sRGB levels (largest channel)."""
    f = renderer.render(scene, method, SIZE)
    img = to_srgb8(f.color, f.mask).astype(np.float64)
    d, mapped, out = _offsets(), _mapped_cells(scene.mesh), []
    for g in _geometry_cells(scene.mesh):
        row = mapped[(np.abs(mapped[:, 1] - g[1]) < 0.05) & (mapped[:, 0] > g[0]) & (mapped[:, 0] < g[0] + 1.2)]
        ref = _bilinear(img, _to_pixel(scene, g + d))
        for c in row:
            e = np.abs(_bilinear(img, _to_pixel(scene, c + d)) - ref).max(axis=1)
            out.append((e.mean(), e.max()))
    return np.array(out)


def test_the_model_is_read_as_the_check_needs():
    mesh = _scene().mesh
    assert len(_geometry_cells(mesh)) == 10 and len(_mapped_cells(mesh)) == 30
    assert set(UV_FRAME) <= set(METHODS)  # every method is in one class or the other


@pytest.mark.parametrize("file_tangents", [True, False], ids=["file-tangents", "generated-tangents"])
@pytest.mark.parametrize("method", UV_FRAME)
def test_mapped_cells_shade_like_the_geometry(renderer, method, file_tangents):
    """Measured on llvmpipe: worst cell mean 1.24 levels, max 4.3, with the file's TANGENT and
    with ours alike. The geometry cell is a smooth-shaded 161-vertex cap and the map holds 8-bit
    normals, so they never agree exactly; 2 levels mean and 8 max allow for that and for
    float32 differences between CPUs, while a wrong frame is 25 to 45 levels off (below)."""
    err = cell_errors(renderer, _scene(file_tangents), method)
    assert len(err) == 30
    assert err[:, 0].max() <= 2.0, err[:, 0].max()
    assert err[:, 1].max() <= 8.0, err[:, 1].max()


def test_a_wrong_handedness_fails_the_check(renderer):
    """The check is not vacuous: tangents whose w is forced to +1 (the mirrored cells' frames
    flipped) put tbn's worst cell 43.3 levels off."""
    m = _scene().mesh
    t = m.tangents.copy()
    t[:, 3] = 1.0
    scene = _scene().with_(mesh=Mesh(m.positions, m.normals, m.uvs, m.indices, t, "w-plus-one"))
    assert cell_errors(renderer, scene, "tbn")[:, 0].max() > 20.0


@pytest.mark.parametrize("method", NO_UV_FRAME)
def test_methods_without_the_uv_frame_are_visibly_off(renderer, method):
    """A finding, held: the paper's eq. 5 methods take their frame about a fixed axis, not the
    map's; on this model their worst cell is 44.0 to 44.7 levels off (fetch 44.0, flat 25.0)."""
    assert cell_errors(renderer, _scene(), method)[:, 0].max() > 15.0
