"""The float64 kernels several methods share: the mirror of the shared method chunks in
shaders/chunks/ (tbn_frame, polar_angles, polar_sincos, polar_stable, polar_rotation, polar_twists),
function by function with the GLSL names, plus what a per-vertex hook's mirror needs (varyings
interpolated as the rasteriser does, gl_FrontFacing) and the polar axes' uniforms.

Every function takes arrays of shape (..., 3) (one row per fragment) where the GLSL takes one
vec3. A method's own kernels are in its folder (methods/<name>/kernels.py); reference/shading.py
mirrors the host's chunks (normal map, Blinn-Phong, alpha mask).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.geometry.polar_frame import PolarAxis, polar_axis
from polarbump_gl.methods.record import Uniforms
from polarbump_gl.scene.scene import Scene
from polarbump_gl.vectors import any_perpendicular, dot, normalize, polar_sincos

# polar-world draws one chart when every vertex normal is this far from +-A: the same
# guarantee two charts give every fragment ((N.A)^2 + (N.A2)^2 <= 1 puts one axis 45 degrees away).
ONE_CHART_MIN_DEG = 45.0


# -- what a vertex hook's mirror needs ------------------------------------------------------
def interpolate(s: Any, per_vertex: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """Per-vertex values at each pixel, with its barycentrics: as GL interpolates a varying.
    corners: (P, 3) vertex indices of each pixel's triangle."""
    return np.einsum("pk,pkc->pc", s.bary, per_vertex[corners])


def front_facing(surface: Any, scene: Any) -> np.ndarray:
    """gl_FrontFacing per pixel: the sign of the triangle's window-space winding (CCW = front),
    which for a triangle in front of a perspective camera is that of dot(face normal, eye - p)."""
    p = scene.mesh.positions[scene.mesh.indices[surface.triangle]]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return dot(face_n, scene.camera.eye - surface.position) >= 0.0


def face_sign(s: Any, scene: Any) -> np.ndarray:
    """(P, 1) +1, or -1 on back faces of a DOUBLE_SIDED material (scene.frag's `face`)."""
    if not scene.material.double_sided:
        return np.ones((len(s.triangle), 1))
    return np.where(front_facing(s, scene), 1.0, -1.0)[:, None]


# -- blinn_phong.glsl's halfway (the per-vertex hooks need it too) ---------------------------
def halfway(l: np.ndarray, v: np.ndarray) -> np.ndarray:
    h = l + v
    len2 = dot(h, h)[..., None]
    return np.where(len2 > 1e-12, h / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), 0.0)


# -- tbn_frame.glsl -------------------------------------------------------------------------
def tbn_frame(n: np.ndarray, tangent: np.ndarray) -> np.ndarray:
    """(..., 3, 3) with columns T, B, N, like GLSL's mat3(t, b, n)."""
    t = tangent[..., :3] - n * dot(n, tangent[..., :3])[..., None]
    len2 = dot(t, t)[..., None]
    t = np.where(len2 > 1e-12, t / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), any_perpendicular(n))
    b = tangent[..., 3:4] * np.cross(n, t)
    return np.stack([t, b, n], axis=-1)


def tbn_to_tangent(tbn: np.ndarray, v: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return normalize(np.einsum("...ij,...i->...j", tbn, v))  # v * M == transpose(M) v


# -- polar_angles.glsl ----------------------------------------------------------------------
def polar_angles(v: np.ndarray) -> np.ndarray:
    """(..., 2): alpha = asin(y), beta = atan2(x, z)."""
    return np.stack([np.arcsin(np.clip(v[..., 1], -1.0, 1.0)), np.arctan2(v[..., 0], v[..., 2])], axis=-1)


def polar_to_tangent(v: np.ndarray, angles_n: np.ndarray) -> np.ndarray:
    angles_v = polar_angles(v)
    d = angles_v[..., 1] - angles_n[..., 1]
    cos_av, sin_av = np.cos(angles_v[..., 0]), np.sin(angles_v[..., 0])
    lyz = np.cos(d) * cos_av
    cos_an, sin_an = np.cos(angles_n[..., 0]), np.sin(angles_n[..., 0])
    return np.stack([cos_av * np.sin(d), sin_av * cos_an - lyz * sin_an, sin_av * sin_an + lyz * cos_an], axis=-1)


# -- polar_sincos.glsl ----------------------------------------------------------------------
def polar_rotate(sc_av: np.ndarray, sc_d: np.ndarray, sc_an: np.ndarray) -> np.ndarray:
    """Eq. 5 from (sin, cos) pairs in the last axis."""
    lyz = sc_d[..., 1] * sc_av[..., 1]
    return np.stack(
        [
            sc_av[..., 1] * sc_d[..., 0],
            sc_av[..., 0] * sc_an[..., 1] - lyz * sc_an[..., 0],
            sc_av[..., 0] * sc_an[..., 0] + lyz * sc_an[..., 1],
        ],
        axis=-1,
    )


def sin_cos(angle: np.ndarray) -> np.ndarray:
    """(..., 2): (sin, cos) of `angle`, the pairs polar_rotate takes."""
    return np.stack([np.sin(angle), np.cos(angle)], axis=-1)


# -- polar_stable.glsl (polar_sincos itself is vectors.polar_sincos) ------------------------
def polar_stable_to_tangent(v: np.ndarray, sc_n: np.ndarray) -> np.ndarray:
    sa, ca, sb, cb = (sc_n[..., k] for k in range(4))
    x = v[..., 0] * cb - v[..., 2] * sb
    lyz = v[..., 0] * sb + v[..., 2] * cb
    return np.stack([x, v[..., 1] * ca - lyz * sa, v[..., 1] * sa + lyz * ca], axis=-1)


# -- polar_rotation.glsl --------------------------------------------------------------------
def polar_safe_sincos(n: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    return polar_sincos(n @ rotation.T)  # rows: R n


def polar_safe_to_tangent(v: np.ndarray, sc_n: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    return polar_stable_to_tangent(v @ rotation.T, sc_n)


# -- polar_twists.glsl ----------------------------------------------------------------------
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


# -- the polar axes a mesh's polar methods use (geometry/polar_frame.py), as uniforms too ------
def polar_axes(scene: Any) -> PolarAxis:
    return polar_axis(scene.mesh)


def polar_rotation_uniforms(scene: Scene, both: bool = False) -> Uniforms:
    """polar_rotation.glsl's u_polar_rotation (and polar-twist's second chart, u_polar_rotation2)."""
    ax = polar_axes(scene)
    return {"u_polar_rotation": ax.rotation, **({"u_polar_rotation2": ax.rotation2} if both else {})}


def polar_frame(axes: PolarAxis) -> np.ndarray:
    """A, A2, A3 = cross(A, A2) as columns: polar_twists.glsl's u_polar_frame."""
    return np.column_stack([axes.axis, axes.axis2, np.cross(axes.axis, axes.axis2)])


def polar_axes_uniforms(scene: Scene) -> Uniforms:
    """polar_twists.glsl's u_polar_axis, u_polar_axis2 and u_polar_frame."""
    ax = polar_axes(scene)
    return {"u_polar_axis": ax.axis, "u_polar_axis2": ax.axis2, "u_polar_frame": polar_frame(ax)}


def polar_world_flags(scene: Scene) -> tuple[str, ...]:
    """POLAR_ONE_CHART where every vertex normal stays ONE_CHART_MIN_DEG from +-A."""
    return ("POLAR_ONE_CHART",) if polar_world_one_chart(polar_axes(scene)) else ()
