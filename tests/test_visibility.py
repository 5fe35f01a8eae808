"""The visibility buffer the reference stands on, checked independently on small scenes:
a float64 point-in-triangle test at pixel centres with a depth test."""

import numpy as np
import pytest

from polarbump_gl.builtin import primitives
from polarbump_gl.reference.frame import visibility_buffer
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.scene import Scene

pytestmark = pytest.mark.gl


def _overlap_scene():
    """Two overlapping triangles at different depths, plus one behind both."""
    p = np.array(
        [
            [-1, -1, 0],
            [1, -1, 0],
            [0, 1, 0],
            [-0.5, -0.8, 0.5],
            [1.2, 0.2, 0.5],
            [-0.3, 1.0, 0.5],
            [-1.5, -0.5, -0.5],
            [1.5, -0.6, -0.5],
            [0.0, 0.4, -0.5],
        ],
        float,
    )
    mesh = Mesh(p, np.tile([0, 0, 1.0], (9, 1)), np.zeros((9, 2)), np.arange(9).reshape(3, 3))
    return Scene(mesh, camera=Camera([0.3, 0.2, 4.0], [0, 0, 0], [0, 1, 0], 45.0))


def _reference_ids(scene, size):
    """(ids (H, W) -1 where empty, bary (H, W, 3), distance to nearest edge in pixels)."""
    w, h = size
    mvp = scene.camera.view_projection(w / h, scene.mesh.bounds)
    clip = np.c_[scene.mesh.positions, np.ones(len(scene.mesh.positions))] @ mvp.T
    ndc = clip[:, :3] / clip[:, 3:4]
    win = np.c_[(ndc[:, 0] + 1) * w / 2, (ndc[:, 1] + 1) * h / 2]
    ys, xs = np.mgrid[0:h, 0:w]
    px = np.stack([xs + 0.5, (h - 1 - ys) + 0.5], -1)  # image row 0 is the top, GL's y = 0 the bottom
    ids = np.full((h, w), -1)
    depth = np.full((h, w), np.inf)
    bary = np.zeros((h, w, 3))
    edge = np.full((h, w), np.inf)
    for t, f in enumerate(scene.mesh.indices):
        a, b, c = win[f]
        area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        lam = []
        for p0, p1 in ((b, c), (c, a), (a, b)):
            e = ((p1[0] - p0[0]) * (px[..., 1] - p0[1]) - (p1[1] - p0[1]) * (px[..., 0] - p0[0])) / area
            lam.append(e)
            edge_px = np.abs(e * area) / np.hypot(*(p1 - p0))
            edge = np.where(edge_px < edge, edge_px, edge)
        lam = np.stack(lam, -1)
        inside = (lam >= 0).all(-1)
        z = lam @ ndc[f, 2]
        take = inside & (z < depth)
        # perspective-correct barycentrics: screen-space weights divided by clip w, renormalised
        persp = lam / clip[f, 3]
        persp /= persp.sum(-1, keepdims=True)
        ids[take], depth[take], bary[take] = t, z[take], persp[take]
    return ids, bary, edge


@pytest.mark.parametrize("make", [_overlap_scene, lambda: Scene(primitives.plane(2.0, 3))])
def test_visibility_ids_and_barycentrics(renderer, make):
    scene = make()
    size = (64, 48)
    mask, tri, bary = visibility_buffer(renderer, scene, size)
    ids, want_bary, edge = _reference_ids(scene, size)
    clear = edge > 1e-3  # pixel centres on an edge may go either way under the fill rule
    assert clear.sum() > 0.9 * clear.size
    assert (mask[clear] == (ids[clear] >= 0)).all()
    assert (tri[clear & mask] == ids[clear & mask]).all()
    assert mask.sum() > 200
    # float32 barycentrics from GL's interpolator against float64: 1e-4 covers float32 rounding
    # of the attribute interpolation on a 64-pixel frame
    assert np.abs(bary[clear & mask] - want_bary[clear & mask]).max() < 1e-4
