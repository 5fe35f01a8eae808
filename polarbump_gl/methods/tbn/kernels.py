"""float64 mirror of tbn.glsl (its frame: shared_kernels.tbn_frame, tbn_frame.glsl)."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.methods.shared_kernels import tbn_frame


def tbn_space(s: Any, scene: Any) -> np.ndarray:
    """`surface` is a reference.frame.Surface: per-pixel normal, position, uv and named attributes."""
    return tbn_frame(s.normal, s.attributes["tangent"])
