"""float64 mirror of polar_world_lean.glsl, function by function with the same names.

polar-world-lean is polar-world rearranged (the same frame, twist, charts and handedness): its
vertex stage is shared_kernels.polar_world_vertex (chunks/polar_twists.glsl), and the rest is here.
"""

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


def polar_lean_chart(n: np.ndarray, twists: np.ndarray, axes: PolarAxis, one_chart: bool) -> tuple[np.ndarray, ...]:
    """(axis (P, 3), A.N (P,), twist (P, 2)): the chart whose axis is farther from N."""
    p = n @ axes.axis
    if one_chart:
        return np.broadcast_to(axes.axis, n.shape), p, twists[:, :2]
    q = n @ axes.axis2
    second = np.abs(p) > np.abs(q)
    axis = axes.axis + np.where(second, 1.0, 0.0)[:, None] * (axes.axis2 - axes.axis)
    return axis, np.where(second, q, p), np.where(second[:, None], twists[:, 2:], twists[:, :2])


def polar_lean_handedness(twist: np.ndarray) -> np.ndarray:
    return np.where(dot(twist, twist) > 2.25, -1.0, 1.0)


def _scale(axis_n: np.ndarray, twist: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(1 / (|C| |t|) where defined else 0, defined) with |C|^2 = 1 - (A.N)^2."""
    len2 = (1.0 - axis_n * axis_n) * dot(twist, twist)
    ok = len2 > 1e-12
    return np.where(ok, 1.0 / np.sqrt(np.where(ok, len2, 1.0)), 0.0), ok


def polar_lean_to_world(
    n: np.ndarray, axis: np.ndarray, axis_n: np.ndarray, twist: np.ndarray, w, n_map: np.ndarray
) -> np.ndarray:
    r, ok = _scale(axis_n, twist)
    wy = w * n_map[..., 1]
    a = ((n_map[..., 0] * twist[..., 0] - wy * twist[..., 1]) * r)[..., None]
    b = ((n_map[..., 0] * twist[..., 1] + wy * twist[..., 0]) * r)[..., None]
    out = a * np.cross(axis, n) + b * axis + (n_map[..., 2:3] - b * axis_n[..., None]) * n
    return np.where(ok[..., None], out, n)


def polar_lean_to_tangent(
    n: np.ndarray, axis: np.ndarray, axis_n: np.ndarray, twist: np.ndarray, w, v: np.ndarray
) -> np.ndarray:
    r, _ = _scale(axis_n, twist)
    p = np.stack([dot(np.cross(axis, n), v), dot(axis, v) - axis_n * dot(n, v)], axis=-1) * r[..., None]
    t = twist
    return np.stack(
        [t[..., 0] * p[..., 0] + t[..., 1] * p[..., 1], w * (t[..., 0] * p[..., 1] - t[..., 1] * p[..., 0]), dot(n, v)],
        axis=-1,
    )


def polar_world_lean_space(s: Any, scene: Any) -> tuple[np.ndarray, ...]:
    """(N, chart axis, A.N, chart twist, w) per pixel: polar-world's vertex stage on the
    float32 values GL is given, interpolated, then tangent_space()'s decode, flip and chart."""
    mesh = scene.mesh
    axes = polar_axis(mesh)
    one = polar_world_one_chart(axes)
    frame = None if one else polar_frame(axes)
    stored = packed_twist(mesh).astype(np.float32).astype(np.float64)  # what the buffer holds
    per_vertex = stored if frame is None else polar_world_vertex(stored, normalize(mesh.normals), frame)
    twists = interpolate(s, per_vertex, mesh.indices[s.triangle])
    axis, axis_n, twist = polar_lean_chart(s.normal, twists, axes, one)
    w = polar_lean_handedness(twist)
    if scene.material.double_sided:
        back = ~front_facing(s, scene)
        twist = np.where(back[:, None], twist * [1.0, -1.0], twist)
        w = np.where(back, -w, w)
    return s.normal, axis, axis_n, twist, w


def polar_world_lean_space_to_world(ts: tuple, n_map: np.ndarray) -> np.ndarray:
    n, axis, axis_n, twist, w = ts
    return polar_lean_to_world(n, axis, axis_n, twist, w, n_map)


def polar_world_lean_space_to_tangent(ts: tuple, v: np.ndarray) -> np.ndarray:
    n, axis, axis_n, twist, w = ts
    return polar_lean_to_tangent(n, axis, axis_n, twist, w, np.broadcast_to(v, n.shape))
