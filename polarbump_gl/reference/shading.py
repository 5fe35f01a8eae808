"""float64 NumPy mirror of shaders/chunks/*.glsl, function by function, with the same names.

Every function takes arrays of shape (..., 3) (one row per fragment) where the GLSL takes
one vec3, so the two files read side by side. Read the GLSL for the comments on the maths.
Each method's record (methods/registry.py) names its kernels here; reference/kernels.py
dispatches on the record. The per-vertex, world-space methods are in shading_world.py.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from polarbump_gl.geometry.polar_frame import PolarAxis, polar_axis
from polarbump_gl.geometry.trig_table import lookup as _lut_lookup
from polarbump_gl.vectors import any_perpendicular, dot, normalize, polar_sincos  # noqa: F401 (mirrors of GLSL functions)


# -- normal_map_pars.glsl ---------------------------------------------------------------
def texture_bilinear(texels: np.ndarray, uv: np.ndarray, wrap: tuple[str, str] = ("repeat", "repeat")) -> np.ndarray:
    """GL_LINEAR on level 0. texels: (H, W, C), row 0 = top of the image; wrap: (u, v), each
    "repeat" (GL_REPEAT) or "clamp" (GL_CLAMP_TO_EDGE).

    GL's texel centres sit at ((i + 0.5) / W, (j + 0.5) / H) with j counted from v = 0,
    the bottom row, which is the image's last row. GL wraps each of the two texel indices on
    its own: i and i + 1 modulo W, or each clamped to 0 .. W - 1.
    """
    h, w = texels.shape[:2]
    x = uv[..., 0] * w - 0.5
    y = uv[..., 1] * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    i0, i1 = _wrap_index(x0.astype(np.int64), w, wrap[0])
    j0, j1 = _wrap_index(y0.astype(np.int64), h, wrap[1])
    flipped = texels[::-1]  # index by j from the bottom, as GL does
    t00, t10 = flipped[j0, i0], flipped[j0, i1]
    t01, t11 = flipped[j1, i0], flipped[j1, i1]
    return (t00 * (1 - fx) + t10 * fx) * (1 - fy) + (t01 * (1 - fx) + t11 * fx) * fy


def _wrap_index(i: np.ndarray, n: int, mode: str) -> tuple[np.ndarray, np.ndarray]:
    if mode == "clamp":
        return np.clip(i, 0, n - 1), np.clip(i + 1, 0, n - 1)
    return i % n, (i + 1) % n


def sample_normal(texels: np.ndarray, uv: np.ndarray, wrap: tuple[str, str] = ("repeat", "repeat")) -> np.ndarray:
    n = texture_bilinear(texels.astype(np.float64), uv, wrap)
    len2 = dot(n, n)[..., None]
    return np.where(len2 > 1e-12, n / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), [0.0, 0.0, 1.0])


# -- alpha_mask_pars.glsl -----------------------------------------------------------


def alpha_masked(material, uv: np.ndarray) -> np.ndarray:
    """alpha_masked(): True where glTF alphaMode MASK discards the fragment (uv: the base
    colour's coordinates)."""
    a = np.full(len(uv), float(material.alpha))
    if material.alpha_map is not None:
        a = a * texture_bilinear(material.alpha_map.astype(np.float64), uv, material.base_wrap)[:, 0]
    return a < material.alpha_cutoff


# -- blinn_phong_pars.glsl --------------------------------------------------------------
def halfway(l: np.ndarray, v: np.ndarray) -> np.ndarray:
    h = l + v
    len2 = dot(h, h)[..., None]
    return np.where(len2 > 1e-12, h / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), 0.0)


def blinn_phong_gated(
    n: np.ndarray,
    l: np.ndarray,
    h: np.ndarray,
    lit: np.ndarray,
    base: np.ndarray,
    kd: float,
    ks: float,
    shininess: float,
    intensity: float,
    ambient: float,
) -> np.ndarray:
    """Any space; lit: (...,) bool horizon gate. base: (..., 3) linear colour C."""
    lit = np.asarray(lit)[..., None]
    with np.errstate(invalid="ignore"):
        diffuse = np.maximum(dot(n, l), 0.0)[..., None]
        specular = np.maximum(dot(n, h), 0.0)[..., None] ** shininess
        direct = intensity * (kd * base * diffuse + ks * specular)
    return ambient * base + np.where(lit, direct, 0.0)


def blinn_phong(
    n_map: np.ndarray,
    l_t: np.ndarray,
    h_t: np.ndarray,
    base: np.ndarray,
    kd: float,
    ks: float,
    shininess: float,
    intensity: float,
    ambient: float,
) -> np.ndarray:
    """Tangent space, gate L''.z > 0. Returns (..., 3) linear intensity."""
    return blinn_phong_gated(n_map, l_t, h_t, l_t[..., 2] > 0.0, base, kd, ks, shininess, intensity, ambient)


# -- tbn_pars.glsl ----------------------------------------------------------------------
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


# -- polar_pars.glsl --------------------------------------------------------------------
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


# -- polar_stable_pars.glsl, polar_safe_pars.glsl, polar_twist_pars.glsl (hard cases) -------
def polar_stable_to_tangent(v: np.ndarray, sc_n: np.ndarray) -> np.ndarray:
    sa, ca, sb, cb = (sc_n[..., k] for k in range(4))
    x = v[..., 0] * cb - v[..., 2] * sb
    lyz = v[..., 0] * sb + v[..., 2] * cb
    return np.stack([x, v[..., 1] * ca - lyz * sa, v[..., 1] * sa + lyz * ca], axis=-1)


def polar_safe_sincos(n: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    return polar_sincos(n @ rotation.T)  # rows: R n


def polar_safe_to_tangent(v: np.ndarray, sc_n: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    return polar_stable_to_tangent(v @ rotation.T, sc_n)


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


def _polar_axes(scene: Any) -> PolarAxis:
    return polar_axis(scene.mesh)


def _polar_rotation(scene: Any) -> np.ndarray:
    return _polar_axes(scene).rotation


def front_facing(surface: Any, scene: Any) -> np.ndarray:
    """gl_FrontFacing per pixel: the sign of the triangle's window-space winding (CCW = front),
    which for a triangle in front of a perspective camera is that of dot(face normal, eye - p)."""
    p = scene.mesh.positions[scene.mesh.indices[surface.triangle]]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return dot(face_n, scene.camera.eye - surface.position) >= 0.0


def polar_twist_space(surface: Any, scene: Any) -> tuple:
    twists, w = surface.attributes["twist"], surface.attributes["handedness"][:, 0]
    if scene.material.double_sided:  # the DOUBLE_SIDED branch: gamma and w negated on back faces
        back = ~front_facing(surface, scene)
        twists = np.where(back[:, None], twists * [1.0, -1.0, 1.0, -1.0], twists)
        w = np.where(back, -w, w)
    return polar_twist_chart(surface.normal, twists, _polar_axes(scene)) + (w,)


def polar_twist_space_to_tangent(ts: tuple, v: np.ndarray) -> np.ndarray:
    rot, sc_n, twist, w = ts
    return twist_to_uv(
        polar_stable_to_tangent(np.einsum("pij,pj->pi", rot, np.broadcast_to(v, sc_n[:, :3].shape)), sc_n), twist, w
    )


# -- the benchmark variants: flat, fetch, tbn_deriv_pars, polar_lut/vertex_pars.glsl ---------
def flat_to_tangent(n: np.ndarray, v: np.ndarray) -> np.ndarray:
    """METHOD_FLAT: with N' = +Z only N.v matters."""
    return np.stack([np.zeros(v.shape[:-1]), np.zeros(v.shape[:-1]), dot(n, v)], axis=-1)


def fetch_to_tangent(n: np.ndarray, v: np.ndarray) -> np.ndarray:
    """METHOD_FETCH: v untransformed in x and y, N.v in z (the geometric horizon test)."""
    return np.concatenate([v[..., :2], dot(n, v)[..., None]], axis=-1)


def cotangent_frame(s: Any, scene: Any) -> np.ndarray:
    """tbn_deriv_pars.glsl, exactly per triangle instead of from 2x2-quad differences.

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


def polar_rotate(sc_av: np.ndarray, sc_d: np.ndarray, sc_an: np.ndarray) -> np.ndarray:
    """polar_sincos_pars.glsl: eq. 5 from (sin, cos) pairs in the last axis."""
    lyz = sc_d[..., 1] * sc_av[..., 1]
    return np.stack(
        [
            sc_av[..., 1] * sc_d[..., 0],
            sc_av[..., 0] * sc_an[..., 1] - lyz * sc_an[..., 0],
            sc_av[..., 0] * sc_an[..., 0] + lyz * sc_an[..., 1],
        ],
        axis=-1,
    )


def _sin_cos(angle: np.ndarray) -> np.ndarray:
    return np.stack([np.sin(angle), np.cos(angle)], axis=-1)


def polar_lut_space(size: int, filter: str) -> tuple[Callable, Callable]:
    """polar_lut_pars.glsl, with trig_table.lookup emulating the table read."""

    def space(s: Any, scene: Any) -> tuple[np.ndarray, np.ndarray]:
        a = polar_angles(s.normal)
        return a, _lut_lookup(a[..., 0], size, filter)

    def to_tangent(ts: tuple[np.ndarray, np.ndarray], v: np.ndarray) -> np.ndarray:
        angles_n, sc_an = ts
        a = polar_angles(v)
        return polar_rotate(
            _lut_lookup(a[..., 0], size, filter), _lut_lookup(a[..., 1] - angles_n[..., 1], size, filter), sc_an
        )

    return space, to_tangent


def polar_vertex_space(s: Any, scene: Any) -> dict[str, np.ndarray]:
    """scene.vert's METHOD_POLAR_VERTEX: angles per vertex in float64, interpolated with the
    pixel's barycentrics, as GL interpolates the varyings."""
    mesh = scene.mesh
    corners = mesh.indices[s.triangle]
    l = np.asarray(scene.light.direction, dtype=np.float64)
    h = halfway(l, normalize(scene.camera.eye - mesh.positions))

    def interp(per_vertex: np.ndarray) -> np.ndarray:
        return np.einsum("pk,pkc->pc", s.bary, per_vertex[corners])

    return {
        "n": interp(polar_angles(normalize(mesh.normals))),
        "h": interp(polar_angles(h)),
        "l": np.broadcast_to(polar_angles(l), s.normal.shape[:-1] + (2,)),
    }


def polar_angles_to_tangent(angles_v: np.ndarray, angles_n: np.ndarray) -> np.ndarray:
    return polar_rotate(
        _sin_cos(angles_v[..., 0]), _sin_cos(angles_v[..., 1] - angles_n[..., 1]), _sin_cos(angles_n[..., 0])
    )


def polar_vertex_light_to_tangent(ts: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """light_to_tangent's METHOD_POLAR_VERTEX branch: from the interpolated angles alone."""
    return polar_angles_to_tangent(ts["l"], ts["n"]), polar_angles_to_tangent(ts["h"], ts["n"])


# -- the dispatch's per-method adapters: tangent_space(surface, scene) and to_tangent(ts, v) --
# `surface` is a reference.frame.Surface: per-pixel normal, position, uv and named attributes.
def tbn_space(s: Any, scene: Any) -> np.ndarray:
    return tbn_frame(s.normal, s.attributes["tangent"])


def polar_space(s: Any, scene: Any) -> np.ndarray:
    return polar_angles(s.normal)


def polar_space_to_tangent(ts: np.ndarray, v: np.ndarray) -> np.ndarray:
    return polar_to_tangent(v, ts)


def polar_stable_space(s: Any, scene: Any) -> np.ndarray:
    return polar_sincos(s.normal)


def polar_stable_space_to_tangent(ts: np.ndarray, v: np.ndarray) -> np.ndarray:
    return polar_stable_to_tangent(v, ts)


def polar_safe_space(s: Any, scene: Any) -> tuple[np.ndarray, np.ndarray]:
    rotation = _polar_rotation(scene)
    return rotation, polar_safe_sincos(s.normal, rotation)


def polar_safe_space_to_tangent(ts: tuple[np.ndarray, np.ndarray], v: np.ndarray) -> np.ndarray:
    return polar_safe_to_tangent(v, ts[1], ts[0])


def normal_space(s: Any, scene: Any) -> np.ndarray:
    """flat and fetch: the frame is N alone."""
    return s.normal
