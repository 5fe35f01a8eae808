"""float64 mirror of the methods that shade in world space or light per vertex:
tbn_world_pars.glsl, tbn_vertex_pars.glsl, polar_world_pars.glsl and their part of
method_vertex_pars.glsl, function by function with the same names (see shading.py).

Per-vertex stages are evaluated on the mesh's vertices in float64 and interpolated with the
pixel's barycentrics, as GL interpolates the varyings.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.geometry.polar_frame import PolarAxis, packed_twist, polar_axis
from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.mirror.shading import front_facing, halfway, tbn_frame
from polarbump_gl.vectors import dot, normalize

# polar-world draws one chart when every vertex normal is this far from +-A: the same
# guarantee two charts give every fragment ((N.A)^2 + (N.A2)^2 <= 1 puts one axis 45 degrees away).
ONE_CHART_MIN_DEG = 45.0


def _interp(s: Any, per_vertex: np.ndarray, corners: np.ndarray) -> np.ndarray:
    return np.einsum("pk,pkc->pc", s.bary, per_vertex[corners])


def _face_sign(s: Any, scene: Any) -> np.ndarray:
    """(P, 1) +1, or -1 on back faces of a DOUBLE_SIDED material (scene.frag's `face`)."""
    if not scene.material.double_sided:
        return np.ones((len(s.triangle), 1))
    return np.where(front_facing(s, scene), 1.0, -1.0)[:, None]


# -- tbn_world_pars.glsl ------------------------------------------------------------------
def tbn_to_world(tbn: np.ndarray, n_map: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return normalize(np.einsum("...ij,...j->...i", tbn, n_map))


# -- tbn_vertex_pars.glsl -----------------------------------------------------------------
def tbn_light_at_vertex(
    n: np.ndarray, tangent: np.ndarray, l: np.ndarray, h: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    tbn = tbn_frame(n, tangent)
    return np.einsum("...ij,...i->...j", tbn, l), np.einsum("...ij,...i->...j", tbn, h)


def renormalize_or_zero(v: np.ndarray) -> np.ndarray:
    len2 = dot(v, v)[..., None]
    return np.where(len2 > 1e-12, v / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), 0.0)


def tbn_vertex_space(s: Any, scene: Any) -> tuple[np.ndarray, np.ndarray]:
    """method_vertex() of METHOD_TBN_VERTEX per vertex, interpolated, face-flipped."""
    mesh = scene.mesh
    l = np.broadcast_to(np.asarray(scene.light.direction, dtype=np.float64), mesh.positions.shape)
    h = halfway(l, normalize(scene.camera.eye - mesh.positions))
    l_t, h_t = tbn_light_at_vertex(normalize(mesh.normals), tangents_for(mesh), l, h)
    corners, sign = mesh.indices[s.triangle], _face_sign(s, scene)
    return sign * _interp(s, l_t, corners), sign * _interp(s, h_t, corners)


def tbn_vertex_light_to_tangent(ts: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    return normalize(ts[0]), renormalize_or_zero(ts[1])


# -- polar_world_pars.glsl ----------------------------------------------------------------
def polar_world_one_chart(axes: PolarAxis) -> bool:
    return axes.min_angle_deg >= ONE_CHART_MIN_DEG


def polar_world_vertex(t: np.ndarray, n: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """Two charts: (V, 2) stored twists, (V, 3) unit normals -> (V, 4) twist varyings;
    frame: columns A, A2, A3."""
    p, q, r = (n @ frame).T
    k2 = p * p * q * q + r * r
    ok = k2 > 1e-24
    k = np.where(ok, 1.0 / np.sqrt(np.where(ok, k2, 1.0)), 0.0)
    dc, ds = np.where(ok, -p * q * k, 1.0), np.where(ok, -r * k, 0.0)
    return np.column_stack([t, t[:, 0] * dc - t[:, 1] * ds, t[:, 0] * ds + t[:, 1] * dc])


def polar_world_handedness(twists: np.ndarray) -> np.ndarray:
    return np.where(dot(twists[:, :2], twists[:, :2]) > 2.25, -1.0, 1.0)


def polar_world_chart(
    n: np.ndarray, twists: np.ndarray, axes: PolarAxis, one_chart: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(axis (P, 3), A.N (P,), twist (P, 2)): the chart whose axis is farther from N."""
    p = n @ axes.axis
    if one_chart:
        return np.broadcast_to(axes.axis, n.shape), p, twists[:, :2]
    q = n @ axes.axis2
    second = np.abs(p) > np.abs(q)
    return (
        np.where(second[:, None], axes.axis2, axes.axis),
        np.where(second, q, p),
        np.where(second[:, None], twists[:, 2:], twists[:, :2]),
    )


def _frame_and_norm(n: np.ndarray, axis: np.ndarray, axis_n: np.ndarray, twist: np.ndarray):
    c = np.cross(axis, n)
    d = axis - axis_n[:, None] * n
    len2 = ((1.0 - axis_n * axis_n) * dot(twist, twist))[:, None]
    return c, d, len2


def polar_world_to_world(
    n: np.ndarray, axis: np.ndarray, axis_n: np.ndarray, twist: np.ndarray, w: np.ndarray, n_map: np.ndarray
) -> np.ndarray:
    c, d, len2 = _frame_and_norm(n, axis, axis_n, twist)
    wy = w * n_map[..., 1]
    a = (n_map[..., 0] * twist[..., 0] - wy * twist[..., 1])[..., None]
    b = (n_map[..., 0] * twist[..., 1] + wy * twist[..., 0])[..., None]
    out = (a * c + b * d) / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)) + n_map[..., 2:3] * n
    return np.where(len2 > 1e-12, out, n)


def polar_world_to_tangent(
    n: np.ndarray, axis: np.ndarray, axis_n: np.ndarray, twist: np.ndarray, w: np.ndarray, v: np.ndarray
) -> np.ndarray:
    c, d, len2 = _frame_and_norm(n, axis, axis_n, twist)
    k = np.where(len2 > 1e-12, 1.0 / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), 0.0)
    p = np.stack([dot(c, v), dot(d, v)], axis=-1) * k
    t = twist
    return np.stack(
        [t[..., 0] * p[..., 0] + t[..., 1] * p[..., 1], w * (t[..., 0] * p[..., 1] - t[..., 1] * p[..., 0]), dot(n, v)],
        axis=-1,
    )


def polar_world_space(s: Any, scene: Any) -> tuple[np.ndarray, ...]:
    """(N, chart axis, A.N, chart twist, w) per pixel: method_vertex() of METHOD_POLAR_WORLD on
    the float32 values GL is given, interpolated, then tangent_space()'s decode, flip and chart."""
    mesh = scene.mesh
    axes = polar_axis(mesh)
    one = polar_world_one_chart(axes)
    stored = packed_twist(mesh).astype(np.float32).astype(np.float64)  # what the buffer holds
    if one:
        per_vertex = stored
    else:
        frame = np.column_stack([axes.axis, axes.axis2, np.cross(axes.axis, axes.axis2)])
        per_vertex = polar_world_vertex(stored, normalize(mesh.normals), frame)
    twists = _interp(s, per_vertex, mesh.indices[s.triangle])
    w = polar_world_handedness(twists)
    if scene.material.double_sided:
        back = ~front_facing(s, scene)
        flip = [1.0, -1.0] if one else [1.0, -1.0, 1.0, -1.0]
        twists = np.where(back[:, None], twists * flip, twists)
        w = np.where(back, -w, w)
    axis, axis_n, twist = polar_world_chart(s.normal, twists, axes, one)
    return s.normal, axis, axis_n, twist, w


def polar_world_space_to_world(ts: tuple, n_map: np.ndarray) -> np.ndarray:
    n, axis, axis_n, twist, w = ts
    return polar_world_to_world(n, axis, axis_n, twist, w, n_map)


def polar_world_space_to_tangent(ts: tuple, v: np.ndarray) -> np.ndarray:
    n, axis, axis_n, twist, w = ts
    return polar_world_to_tangent(n, axis, axis_n, twist, w, np.broadcast_to(v, n.shape))
