"""float64 mirror of fetch.glsl."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.vectors import dot


def normal_space(s: Any, scene: Any) -> np.ndarray:
    """The frame is N alone."""
    return s.normal


def fetch_to_tangent(n: np.ndarray, v: np.ndarray) -> np.ndarray:
    """v untransformed in x and y, N.v in z (the geometric horizon test)."""
    return np.concatenate([v[..., :2], dot(n, v)[..., None]], axis=-1)
