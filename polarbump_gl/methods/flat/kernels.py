"""float64 mirror of flat.glsl."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.vectors import dot


def normal_space(s: Any, scene: Any) -> np.ndarray:
    """The frame is N alone."""
    return s.normal


def flat_to_tangent(n: np.ndarray, v: np.ndarray) -> np.ndarray:
    """With N' = +Z only N.v matters."""
    return np.stack([np.zeros(v.shape[:-1]), np.zeros(v.shape[:-1]), dot(n, v)], axis=-1)
