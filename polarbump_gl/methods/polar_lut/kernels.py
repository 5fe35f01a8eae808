"""float64 mirror of polar_lut.glsl, with trig_table.lookup emulating the table read."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from polarbump_gl.geometry.trig_table import lookup as _lut_lookup
from polarbump_gl.methods.shared_kernels import polar_angles, polar_rotate


def polar_lut_space(size: int, filter: str) -> tuple[Callable, Callable]:
    """(tangent_space, to_tangent) of the variant with a `size`-entry table and `filter`."""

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
