"""float64 mirror of polar_safe.glsl (chunks/polar_rotation.glsl: shared_kernels)."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.shared_kernels import polar_axes, polar_safe_sincos, polar_safe_to_tangent


def polar_safe_space(s: Any, scene: Any) -> tuple[np.ndarray, np.ndarray]:
    rotation = polar_axes(scene).rotation
    return rotation, polar_safe_sincos(s.normal, rotation)


def polar_safe_space_to_tangent(ts: tuple[np.ndarray, np.ndarray], v: np.ndarray) -> np.ndarray:
    return polar_safe_to_tangent(v, ts[1], ts[0])
