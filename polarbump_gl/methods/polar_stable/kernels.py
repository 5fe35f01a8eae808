"""float64 mirror of polar_stable.glsl (chunks/polar_stable.glsl: shared_kernels)."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.shared_kernels import polar_stable_to_tangent
from polarbump_gl.vectors import polar_sincos


def polar_stable_space(s: Any, scene: Any) -> np.ndarray:
    return polar_sincos(s.normal)


def polar_stable_space_to_tangent(ts: np.ndarray, v: np.ndarray) -> np.ndarray:
    return polar_stable_to_tangent(v, ts)
