"""float64 mirror of tbn_world.glsl (its frame: shared_kernels.tbn_frame)."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.shared_kernels import tbn_frame
from polarbump_gl.vectors import normalize


def tbn_to_world(tbn: np.ndarray, n_map: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return normalize(np.einsum("...ij,...j->...i", tbn, n_map))


def tbn_world_space(s: Any, scene: Any) -> np.ndarray:
    """The frame from the interpolated tangent attribute, as tbn's."""
    return tbn_frame(s.normal, s.attributes["tangent"])
