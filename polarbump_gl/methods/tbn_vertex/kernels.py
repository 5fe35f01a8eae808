"""float64 mirror of tbn_vertex.glsl: the vertex hook evaluated on the mesh's vertices in float64
and interpolated with the pixel's barycentrics, as GL interpolates the varyings."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.methods.shared_kernels import face_sign, halfway, interpolate, tbn_frame
from polarbump_gl.vectors import dot, normalize


def tbn_light_at_vertex(
    n: np.ndarray, tangent: np.ndarray, l: np.ndarray, h: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    tbn = tbn_frame(n, tangent)
    return np.einsum("...ij,...i->...j", tbn, l), np.einsum("...ij,...i->...j", tbn, h)


def renormalize_or_zero(v: np.ndarray) -> np.ndarray:
    len2 = dot(v, v)[..., None]
    return np.where(len2 > 1e-12, v / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), 0.0)


def tbn_vertex_space(s: Any, scene: Any) -> tuple[np.ndarray, np.ndarray]:
    """The vertex hook per vertex in float64, interpolated, face-flipped."""
    mesh = scene.mesh
    l = np.broadcast_to(np.asarray(scene.vertex_light_direction(), dtype=np.float64), mesh.positions.shape)
    h = halfway(l, normalize(scene.camera.eye - mesh.positions))
    l_t, h_t = tbn_light_at_vertex(normalize(mesh.normals), tangents_for(mesh), l, h)
    corners, sign = mesh.indices[s.triangle], face_sign(s, scene)
    return sign * interpolate(s, l_t, corners), sign * interpolate(s, h_t, corners)


def tbn_vertex_light_to_tangent(ts: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    return normalize(ts[0]), renormalize_or_zero(ts[1])
