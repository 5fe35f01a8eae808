"""float64 mirror of polar_twist.glsl, function by function with the same names."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.geometry.polar_frame import PolarAxis
from polarbump_gl.methods.shared_kernels import front_facing, polar_axes, polar_stable_to_tangent
from polarbump_gl.vectors import dot, polar_sincos


def polar_twist_chart(n: np.ndarray, twists: np.ndarray, axes: PolarAxis) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rotation per pixel (P, 3, 3), sin/cos (P, 4), twist (P, 2)): the chart farther from N."""
    n1, n2 = n @ axes.rotation.T, n @ axes.rotation2.T
    second = np.abs(n1[..., 1]) > np.abs(n2[..., 1])
    rot = np.where(second[:, None, None], axes.rotation2, axes.rotation)
    return rot, polar_sincos(np.where(second[:, None], n2, n1)), np.where(second[:, None], twists[:, 2:], twists[:, :2])


def twist_to_uv(p: np.ndarray, twist: np.ndarray, w: np.ndarray) -> np.ndarray:
    len2 = dot(twist, twist)[..., None]
    cs = np.where(len2 > 1e-12, twist / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), [1.0, 0.0])
    c, s = cs[..., 0], cs[..., 1]
    return np.stack([c * p[..., 0] + s * p[..., 1], w * (c * p[..., 1] - s * p[..., 0]), p[..., 2]], axis=-1)


def polar_twist_space(surface: Any, scene: Any) -> tuple:
    twists, w = surface.attributes["twist"], surface.attributes["handedness"][:, 0]
    if scene.material.double_sided:  # the DOUBLE_SIDED branch: gamma and w negated on back faces
        back = ~front_facing(surface, scene)
        twists = np.where(back[:, None], twists * [1.0, -1.0, 1.0, -1.0], twists)
        w = np.where(back, -w, w)
    return polar_twist_chart(surface.normal, twists, polar_axes(scene)) + (w,)


def polar_twist_space_to_tangent(ts: tuple, v: np.ndarray) -> np.ndarray:
    rot, sc_n, twist, w = ts
    return twist_to_uv(
        polar_stable_to_tangent(np.einsum("pij,pj->pi", rot, np.broadcast_to(v, sc_n[:, :3].shape)), sc_n), twist, w
    )
