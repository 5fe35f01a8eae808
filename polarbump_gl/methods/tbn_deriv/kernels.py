"""float64 mirror of tbn_deriv.glsl: the cotangent frame, exactly per triangle."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.shared_kernels import tbn_frame
from polarbump_gl.vectors import dot


def cotangent_frame(s: Any, scene: Any) -> np.ndarray:
    """tbn_deriv.glsl's cotangent_frame, exactly per triangle instead of from 2x2-quad differences.

    On a triangle p = p0 + P_u (u - u0) + P_v (v - v0), so the GLSL's cotangent vectors are
    t = J cross(P_v, n), b = J cross(n, P_u) with J = det d(u,v)/d(x,y). Unnormalised,
    J P_v = Pv / A and J P_u = Pu / A, where Pv = e2 du1 - e1 du2, Pu = e1 dv2 - e2 dv1 and A
    is the triangle's signed area on screen; a zero-area UV triangle gives J = 0.
    """
    mesh = scene.mesh
    p, uv = mesh.positions[mesh.indices], mesh.uvs[mesh.indices]  # per triangle, indexed by pixel below
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    det_uv = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    pu = e1 * d2[:, 1:2] - e2 * d1[:, 1:2]
    pv = e2 * d1[:, 0:1] - e1 * d2[:, 0:1]
    h, w = s.mask.shape
    clip = np.concatenate([p, np.ones(p.shape[:2] + (1,))], -1) @ scene.camera.view_projection(w / h, mesh.bounds).T
    ndc = clip[..., :2] / clip[..., 3:]
    a, b = ndc[:, 1] - ndc[:, 0], ndc[:, 2] - ndc[:, 0]
    sign = np.sign(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]) * (det_uv != 0.0)
    tri, n = s.triangle, s.normal
    t = sign[tri, None] * np.cross(pv[tri], n)
    bt = sign[tri, None] * np.cross(n, pu[tri])
    w4 = np.where(dot(np.cross(n, t), bt) < 0.0, -1.0, 1.0)[:, None]
    m = np.maximum(dot(t, t), dot(bt, bt))[:, None]
    t = t / np.sqrt(np.where(m > 0.0, m, 1.0))
    return tbn_frame(n, np.concatenate([t, w4], axis=-1))
