"""float64 mirror of polar_world.glsl, function by function with the same names; its vertex
stage (chunks/polar_twists.glsl) is shared_kernels.polar_world_vertex, evaluated on the mesh's
vertices in float64 and interpolated with the pixel's barycentrics, as GL interpolates the varyings."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.geometry.polar_frame import PolarAxis, packed_twist, polar_axis
from polarbump_gl.methods.shared_kernels import (
    front_facing,
    interpolate,
    polar_frame,
    polar_world_one_chart,
    polar_world_vertex,
)
from polarbump_gl.vectors import dot, normalize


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
    """(N, chart axis, A.N, chart twist, w) per pixel: the vertex hook on the float32 values GL
    is given, interpolated, then tangent_space()'s decode, flip and chart."""
    mesh = scene.mesh
    axes = polar_axis(mesh)
    one = polar_world_one_chart(axes)
    stored = packed_twist(mesh).astype(np.float32).astype(np.float64)  # what the buffer holds
    if one:
        per_vertex = stored
    else:
        per_vertex = polar_world_vertex(stored, normalize(mesh.normals), polar_frame(axes))
    twists = interpolate(s, per_vertex, mesh.indices[s.triangle])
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
