"""Generated tangents: analytic on the UV sphere, w = -1 on mirrored UVs, always a unit frame."""

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.geometry.tangents import compute_tangents
from polarbump_gl.scene.mesh import Mesh


def _check_frame(mesh, tan):
    assert np.isfinite(tan).all()
    # float64 Gram-Schmidt: unit length and orthogonality hold to rounding, 1e-9 is generous
    assert np.abs(np.linalg.norm(tan[:, :3], axis=1) - 1).max() < 1e-9
    assert np.abs(np.sum(tan[:, :3] * mesh.normals, axis=1)).max() < 1e-9
    assert set(np.unique(tan[:, 3])) <= {-1.0, 1.0}


def test_uv_sphere_tangent_within_1_degree_of_analytic():
    mesh = primitives.uv_sphere(1.0, 64, 32)
    tan = compute_tangents(mesh)
    _check_frame(mesh, tan)
    beta = np.arctan2(mesh.positions[:, 0], mesh.positions[:, 2])
    analytic = np.column_stack([np.cos(beta), np.zeros_like(beta), -np.sin(beta)])
    not_pole = np.abs(mesh.normals[:, 1]) < 0.999  # the tangent is undefined at the poles
    err = np.degrees(np.arccos(np.clip(np.sum(tan[:, :3] * analytic, axis=1), -1, 1)))
    seam = np.isin(mesh.uvs[:, 0], (0.0, 1.0))
    assert err[not_pole & ~seam].max() < 1.0
    # the seam's duplicates each keep their own side's tangent, as MikkTSpace does: off by up to
    # half a cell (360 / 64 / 2 = 2.81 degrees); test_mikktspace holds them to the reference
    assert err[not_pole & seam].max() < 360 / 64 / 2 + 0.01
    assert (tan[:, 3] == 1.0).all()


def test_mirrored_quad_gets_w_minus_one():
    quad = primitives.plane(1.0, 1)
    mirrored = Mesh(quad.positions, quad.normals, np.column_stack([1 - quad.uvs[:, 0], quad.uvs[:, 1]]), quad.indices)
    t_plain, t_mirror = compute_tangents(quad), compute_tangents(mirrored)
    _check_frame(quad, t_plain)
    _check_frame(mirrored, t_mirror)
    assert np.allclose(t_plain, [[1, 0, 0, 1]] * 4)
    assert np.allclose(t_mirror, [[-1, 0, 0, -1]] * 4)  # +u now runs along -X, and B = w N x T stays +Y


def test_degenerate_uvs_fall_back_to_a_unit_frame():
    quad = primitives.plane(1.0, 1)
    for uvs in (np.zeros((4, 2)), np.column_stack([np.linspace(0, 1, 4), np.linspace(0, 1, 4)])):
        m = Mesh(quad.positions, quad.normals, uvs, quad.indices)
        _check_frame(m, compute_tangents(m))
