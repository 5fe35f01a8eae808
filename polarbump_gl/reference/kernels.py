"""The reference's dispatch: each method's fragment hook in float64, on the method's record.

Each function takes a Method or its name; the kernels come from the record (methods/<name>/record.py).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.record import Kernels, Method
from polarbump_gl.methods.registry import get_method
from polarbump_gl.vectors import dot


def kernels_of(method: Method | str) -> Kernels:
    return (get_method(method) if isinstance(method, str) else method).kernels


def tangent_space(method: Method | str, surface: Any, scene: Any) -> Any:
    return kernels_of(method).tangent_space(surface, scene)


def to_tangent(method: Method | str, ts: Any, v: np.ndarray) -> np.ndarray:
    k = kernels_of(method)
    if k.to_tangent is None:
        raise ValueError(f"method {method!r} has no to_tangent(ts, v): its L'' and H'' are interpolated")
    return k.to_tangent(ts, v)


def light_to_tangent(method: Method | str, ts: Any, l: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(L'', H''); H'' = 0 where H = 0 (L = -V), as chunks/light_to_tangent.glsl does."""
    k = kernels_of(method)
    if k.light_to_tangent is not None:
        return k.light_to_tangent(ts)
    to = k.to_tangent
    if to is None:  # a record without either (tests/test_method_records.py refuses one)
        raise ValueError(f"method {method!r} has neither light_to_tangent nor to_tangent")
    with np.errstate(invalid="ignore", divide="ignore"):
        h_t = np.where((dot(h, h) > 0.0)[..., None], to(ts, h), 0.0)
    return to(ts, l), h_t


def normal_to_world(method: Method | str, ts: Any, n_map: np.ndarray) -> np.ndarray:
    to_world = kernels_of(method).normal_to_world
    if to_world is None:
        raise ValueError(f"method {method!r} does not shade in world space: no normal_to_world(ts, n_map)")
    return to_world(ts, n_map)
