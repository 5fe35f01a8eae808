"""Light: one directional light plus ambient."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Light:
    """direction points *towards* the light, in world space; it is normalised here."""

    direction: np.ndarray = field(default_factory=lambda: np.array([0.45, 0.7, 0.55]))
    intensity: float = 1.0
    ambient: float = 0.08

    def __post_init__(self) -> None:
        d = np.asarray(self.direction, dtype=np.float64)
        n = np.linalg.norm(d)
        if not np.isfinite(d).all() or n == 0:
            raise ValueError("light direction must be a finite, non-zero vector")
        self.direction = d / n
