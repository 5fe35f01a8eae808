"""How input maps to motion (tests replay the same numbers offscreen), and the normal scale's
steps."""

from __future__ import annotations

import numpy as np

from polarbump_gl.metrics import ERROR_BASELINE

ORBIT_DEG_PER_PX = 0.4  # left-drag: degrees of orbit per pixel
LIGHT_DEG_PER_PX = 0.4  # right-drag: degrees the light turns per pixel
LIGHT_DEG_PER_KEY = 5.0  # one arrow-key press
ZOOM_PER_STEP = 0.9  # one wheel step up multiplies the eye distance by this
ZOOM_RANGE = (0.05, 20.0)  # eye distance limits, as multiples of the starting distance
SCALE_STEP = 2.0**0.25  # one + / - press multiplies the normal scale by this
SCALE_STEPS = (-8, 8)  # at most 4x smaller or larger than the starting scale
DIFF_REFERENCE = ERROR_BASELINE  # the diff view's reference method
TITLE_EVERY_S = 0.25


def rescale_normals(normals: np.ndarray, factor: float) -> np.ndarray:
    """A map decoded with scale s -> the same map decoded with scale factor * s.

    decode_normal_map gives normalize(s * xy, z); scaling that xy by `factor` and
    normalising again is normalize(factor * s * xy, z), whatever the first length was.
    """
    n = normals.astype(np.float64)
    n[..., :2] *= factor
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return n.astype(np.float32)


class NormalScale:
    """The scene's normal maps at SCALE_STEP ** k times the starting scale, one array per k
    kept alive: the renderer's texture cache is keyed by the array, so revisits are free."""

    def __init__(self, materials, start_scale: float):
        self.materials = [m for m in materials if m.normal_map is not None]
        self.start = float(start_scale)
        self.step = 0
        self._maps = {0: [m.normal_map for m in self.materials]}

    @property
    def scale(self) -> float:
        return self.start * SCALE_STEP**self.step

    def change(self, steps: int) -> bool:
        k = int(np.clip(self.step + steps, *SCALE_STEPS))
        if k == self.step or not self.materials or self.start == 0:
            return False  # a map decoded at scale 0 is flat: no scale can bring its bumps back
        if k not in self._maps:
            self._maps[k] = [rescale_normals(n, SCALE_STEP**k) for n in self._maps[0]]
        for m, n in zip(self.materials, self._maps[k]):
            m.normal_map = n
        self.step = k
        return True
