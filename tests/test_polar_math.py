"""Eq. 5 of the paper against an explicit rotation matrix, in float64 (NumPy mirror of the GLSL)."""

import numpy as np

from polarbump_gl.methods import shared_kernels as shading


def _random_unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _rotation(alpha_n, beta_n):
    """R = Rx(alpha_n) Ry(beta_n): the rotation docs/method.md derives eq. 5 from."""
    ca, sa, cb, sb = np.cos(alpha_n), np.sin(alpha_n), np.cos(beta_n), np.sin(beta_n)
    ry = np.array([[cb, 0, -sb], [0, 1, 0], [sb, 0, cb]])
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    return rx @ ry


def test_eq5_equals_rotation_matrix_all_quadrants():
    rng = np.random.default_rng(5)
    l, n = _random_unit(rng, 20000), _random_unit(rng, 20000)
    # every atan2 quadrant of both vectors is present
    for v in (l, n):
        assert {(sx, sz) for sx, sz in zip(np.sign(v[:, 0]), np.sign(v[:, 2]))} >= {(1, 1), (1, -1), (-1, 1), (-1, -1)}
    angles_n = shading.polar_angles(n)
    got = shading.polar_to_tangent(l, angles_n)
    want = np.array([_rotation(a, b) @ v for (a, b), v in zip(angles_n, l)])
    # float64 trig on unit vectors: rounding stays near 1e-15; 1e-12 leaves room without hiding a sign error
    assert np.abs(got - want).max() < 1e-12
    # R takes N to +Z
    to_z = shading.polar_to_tangent(n, angles_n)
    assert np.abs(to_z - [0, 0, 1]).max() < 1e-12


def test_polar_frame_rows_match_method_md():
    """The implied frame: T = (cos b, 0, -sin b), B = (-sin a sin b, cos a, -sin a cos b)."""
    rng = np.random.default_rng(7)
    n = _random_unit(rng, 1000)
    a, b = shading.polar_angles(n).T
    t = np.column_stack([np.cos(b), np.zeros_like(b), -np.sin(b)])
    bt = np.column_stack([-np.sin(a) * np.sin(b), np.cos(a), -np.sin(a) * np.cos(b)])
    ang = shading.polar_angles(n)
    assert np.abs(shading.polar_to_tangent(t, ang) - [1, 0, 0]).max() < 1e-12  # same 1e-12 rounding bound
    assert np.abs(shading.polar_to_tangent(bt, ang) - [0, 1, 0]).max() < 1e-12
