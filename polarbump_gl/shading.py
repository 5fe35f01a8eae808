"""float64 NumPy mirror of shaders/chunks/*.glsl, function by function, with the same names.

Every function takes arrays of shape (..., 3) (one row per fragment) where the GLSL takes
one vec3, so the two files read side by side. Read the GLSL for the comments on the maths.
"""
from __future__ import annotations

import numpy as np


def dot(a, b):
    return np.sum(a * b, axis=-1)


def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# -- normal_map_pars.glsl ---------------------------------------------------------------
def texture_bilinear(texels: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """GL_LINEAR on level 0 with GL_REPEAT. texels: (H, W, C), row 0 = top of the image.

    GL's texel centres sit at ((i + 0.5) / W, (j + 0.5) / H) with j counted from v = 0,
    the bottom row, which is the image's last row.
    """
    h, w = texels.shape[:2]
    x = uv[..., 0] * w - 0.5
    y = uv[..., 1] * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    i0, j0 = x0.astype(np.int64) % w, y0.astype(np.int64) % h
    i1, j1 = (i0 + 1) % w, (j0 + 1) % h
    flipped = texels[::-1]  # index by j from the bottom, as GL does
    t00, t10 = flipped[j0, i0], flipped[j0, i1]
    t01, t11 = flipped[j1, i0], flipped[j1, i1]
    return (t00 * (1 - fx) + t10 * fx) * (1 - fy) + (t01 * (1 - fx) + t11 * fx) * fy


def sample_normal(texels: np.ndarray, uv: np.ndarray) -> np.ndarray:
    n = texture_bilinear(texels.astype(np.float64), uv)
    len2 = dot(n, n)[..., None]
    return np.where(len2 > 1e-12, n / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), [0.0, 0.0, 1.0])


# -- blinn_phong_pars.glsl --------------------------------------------------------------
def halfway(l, v):
    h = l + v
    len2 = dot(h, h)[..., None]
    return np.where(len2 > 1e-12, h / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), 0.0)


def blinn_phong(n_map, l_t, h_t, base, kd, ks, shininess, intensity, ambient):
    """base: (..., 3) linear colour C. Returns (..., 3) linear intensity."""
    lit = (l_t[..., 2] > 0.0)[..., None]
    with np.errstate(invalid="ignore"):
        diffuse = np.maximum(dot(n_map, l_t), 0.0)[..., None]
        specular = np.maximum(dot(n_map, h_t), 0.0)[..., None] ** shininess
        direct = intensity * (kd * base * diffuse + ks * specular)
    return ambient * base + np.where(lit, direct, 0.0)


# -- tbn_pars.glsl ----------------------------------------------------------------------
def any_perpendicular(n):
    a = np.eye(3)[np.argmin(np.abs(n), axis=-1)]  # GLSL: ties go to x, then y, as argmin does
    return normalize(a - n * dot(n, a)[..., None])


def tbn_frame(n, tangent):
    """(..., 3, 3) with columns T, B, N, like GLSL's mat3(t, b, n)."""
    t = tangent[..., :3] - n * dot(n, tangent[..., :3])[..., None]
    len2 = dot(t, t)[..., None]
    t = np.where(len2 > 1e-12, t / np.sqrt(np.where(len2 > 1e-12, len2, 1.0)), any_perpendicular(n))
    b = tangent[..., 3:4] * np.cross(n, t)
    return np.stack([t, b, n], axis=-1)


def tbn_to_tangent(tbn, v):
    with np.errstate(invalid="ignore"):
        return normalize(np.einsum("...ij,...i->...j", tbn, v))  # v * M == transpose(M) v


# -- polar_pars.glsl --------------------------------------------------------------------
def polar_angles(v):
    """(..., 2): alpha = asin(y), beta = atan2(x, z)."""
    return np.stack([np.arcsin(np.clip(v[..., 1], -1.0, 1.0)), np.arctan2(v[..., 0], v[..., 2])], axis=-1)


def polar_to_tangent(v, angles_n):
    angles_v = polar_angles(v)
    d = angles_v[..., 1] - angles_n[..., 1]
    cos_av, sin_av = np.cos(angles_v[..., 0]), np.sin(angles_v[..., 0])
    lyz = np.cos(d) * cos_av
    cos_an, sin_an = np.cos(angles_n[..., 0]), np.sin(angles_n[..., 0])
    return np.stack([cos_av * np.sin(d), sin_av * cos_an - lyz * sin_an, sin_av * sin_an + lyz * cos_an], axis=-1)


# -- tangent_space_pars.glsl: the dispatch ------------------------------------------------
# method name -> (tangent_space(surface, scene) -> ts, to_tangent(ts, v) -> v'').
# `surface` is a reference.Surface: per-pixel normal, position, uv and named attributes.
TANGENT_SPACES = {
    "tbn": (lambda s, scene: tbn_frame(s.normal, s.attributes["tangent"]), tbn_to_tangent),
    "polar": (lambda s, scene: polar_angles(s.normal), lambda ts, v: polar_to_tangent(v, ts)),
    # -- hard-case variants (issue 4) go here --
    # -- benchmark variants (issue 5) go here --
}


def tangent_space(method: str, surface, scene):
    try:
        return TANGENT_SPACES[method][0](surface, scene)
    except KeyError:
        raise ValueError(f"the reference has no tangent space for method {method!r}") from None


def to_tangent(method: str, ts, v):
    return TANGENT_SPACES[method][1](ts, v)
