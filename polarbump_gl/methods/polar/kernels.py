"""float64 mirror of polar.glsl (eq. 5: shared_kernels.polar_angles, polar_to_tangent)."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.shared_kernels import polar_angles, polar_to_tangent


def polar_space(s: Any, scene: Any) -> np.ndarray:
    return polar_angles(s.normal)


def polar_space_to_tangent(ts: np.ndarray, v: np.ndarray) -> np.ndarray:
    return polar_to_tangent(v, ts)
