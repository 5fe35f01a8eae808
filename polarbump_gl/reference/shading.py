"""float64 NumPy mirror of the host's chunks (shaders/chunks/normal_map.glsl, alpha_mask.glsl,
blinn_phong.glsl), function by function, with the same names.

Every function takes arrays of shape (..., 3) (one row per fragment) where the GLSL takes
one vec3, so the two files read side by side. Read the GLSL for the comments on the maths.
Each method's own kernels are in its folder (methods/<name>/kernels.py), the ones several
methods share in methods/shared_kernels.py; reference/kernels.py dispatches on the record.
"""

from __future__ import annotations

import numpy as np

from polarbump_gl.vectors import dot


# -- normal_map.glsl --------------------------------------------------------------------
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


# -- alpha_mask.glsl ----------------------------------------------------------------


def alpha_masked(material, uv: np.ndarray) -> np.ndarray:
    """alpha_masked(): True where glTF alphaMode MASK discards the fragment (uv: the base
    colour's coordinates)."""
    a = np.full(len(uv), float(material.alpha))
    if material.alpha_map is not None:
        a = a * texture_bilinear(material.alpha_map.astype(np.float64), uv, material.base_wrap)[:, 0]
    return a < material.alpha_cutoff


# -- blinn_phong.glsl (its halfway: methods/shared_kernels.py, which the per-vertex hooks need too)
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
