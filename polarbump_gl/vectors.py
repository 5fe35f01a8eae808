"""Vector helpers shared by geometry, the reference and the commands: one safe normalise, one
Rodrigues rotation, one perpendicular fallback, one polar sin/cos. Rows are vectors: every
function takes arrays of shape (..., 3)."""

from __future__ import annotations

import numpy as np


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def normalize(v: np.ndarray) -> np.ndarray:
    """v / |v|, as GLSL normalize(): a zero row gives NaN (callers that can meet one use unit_rows)."""
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(...,) a . b of 3-vectors, summed as np.sum(a * b, axis=-1) sums them (the same bits)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def length3(v: np.ndarray) -> np.ndarray:
    """(..., 1) |v| of 3-vectors: np.linalg.norm's sum ((x^2 + y^2) + z^2, the same bits)
    without its generic reduction, several times slower on long arrays of short rows."""
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return np.sqrt(x * x + y * y + z * z)[..., None]


def unit_rows(v: np.ndarray, eps: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(v / |v|, |v| > eps): rows no longer than eps are returned unchanged and flagged False."""
    v = np.asarray(v)  # keeps float32 rows float32
    n = length3(v) if v.shape[-1] == 3 else np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > eps, n, 1.0), n[..., 0] > eps


def rotation(axis, degrees: float) -> np.ndarray:
    """3x3 rotation by `degrees` about `axis`, right-handed (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) * c + s * k + (1.0 - c) * np.outer(a, a)


def any_perpendicular(n: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to unit n: the axis least aligned with n, made orthogonal.
    The same fallback chunks/tbn_frame.glsl takes per fragment; ties go to x, then y, as argmin does."""
    a = np.eye(3)[np.argmin(np.abs(n), axis=-1)]
    return normalize(a - n * dot(n, a)[..., None])


def polar_sincos(n: np.ndarray) -> np.ndarray:
    """(..., 4): sin alpha, cos alpha, sin beta, cos beta of unit n (docs/method.md, eq. 2),
    from the components without asin/atan2; beta = 0 at the pole."""
    cos_a = np.hypot(n[..., 0], n[..., 2])
    safe = np.where(cos_a > 0.0, cos_a, 1.0)
    sb = np.where(cos_a > 0.0, n[..., 0] / safe, 0.0)
    cb = np.where(cos_a > 0.0, n[..., 2] / safe, 1.0)
    return np.stack([n[..., 1], cos_a, sb, cb], axis=-1)
