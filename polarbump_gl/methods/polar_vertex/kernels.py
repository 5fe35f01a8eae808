"""float64 mirror of polar_vertex.glsl: its vertex hook per vertex in float64, interpolated
with the pixel's barycentrics as GL interpolates the varyings, then its light_to_tangent."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.shared_kernels import halfway, interpolate, polar_angles, polar_rotate, sin_cos
from polarbump_gl.vectors import normalize


def polar_vertex_space(s: Any, scene: Any) -> dict[str, np.ndarray]:
    """The vertex hook: angles per vertex in float64, interpolated with the pixel's
    barycentrics, as GL interpolates the varyings."""
    mesh = scene.mesh
    corners = mesh.indices[s.triangle]
    l = np.asarray(scene.vertex_light_direction(), dtype=np.float64)
    h = halfway(l, normalize(scene.camera.eye - mesh.positions))
    return {
        "n": interpolate(s, polar_angles(normalize(mesh.normals)), corners),
        "h": interpolate(s, polar_angles(h), corners),
        "l": np.broadcast_to(polar_angles(l), s.normal.shape[:-1] + (2,)),
    }


def polar_angles_to_tangent(angles_v: np.ndarray, angles_n: np.ndarray) -> np.ndarray:
    return polar_rotate(
        sin_cos(angles_v[..., 0]), sin_cos(angles_v[..., 1] - angles_n[..., 1]), sin_cos(angles_n[..., 0])
    )


def polar_vertex_light_to_tangent(ts: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """polar_vertex.glsl's light_to_tangent: from the interpolated angles alone."""
    return polar_angles_to_tangent(ts["l"], ts["n"]), polar_angles_to_tangent(ts["h"], ts["n"])
