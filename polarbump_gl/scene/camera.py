"""Camera: a pinhole look-at camera; near/far come from the scene bounds."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike


@dataclass
class Camera:
    eye: np.ndarray
    target: np.ndarray
    up: np.ndarray = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    fov_y: float = 40.0  # vertical field of view, degrees

    def __post_init__(self) -> None:
        self.eye = np.asarray(self.eye, dtype=np.float64)
        self.target = np.asarray(self.target, dtype=np.float64)
        self.up = np.asarray(self.up, dtype=np.float64)
        f = self.target - self.eye
        if not (np.isfinite(f).all() and np.linalg.norm(f) > 0):
            raise ValueError("camera eye and target must differ")
        if np.linalg.norm(np.cross(f, self.up)) <= 1e-12 * np.linalg.norm(f) * np.linalg.norm(self.up):
            raise ValueError("camera up must not be parallel to the view direction")
        if not 0.0 < self.fov_y < 180.0:
            raise ValueError("fov must be between 0 and 180 degrees")

    @classmethod
    def framing(
        cls, points: ArrayLike, direction: ArrayLike = (1.0, 0.75, 1.35), fov_y: float = 40.0, margin: float = 1.05
    ) -> Camera:
        """A camera that looks at the centre of the points' bounding box from `direction`, as
        close as it can while every point stays in view, with `margin`. It fits a square frame,
        so every landscape frame (800x600, 1920x1080) shows everything too."""
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        centre = (p.min(axis=0) + p.max(axis=0)) / 2
        d = np.asarray(direction, dtype=np.float64)
        d = d / np.linalg.norm(d)
        side = np.cross(-d, (0.0, 1.0, 0.0))
        side /= np.linalg.norm(side)
        up = np.cross(side, -d)
        rel = p - centre
        tan_half = np.tan(np.radians(fov_y) / 2) / margin
        # a point at depth `rel . d` towards the eye is in view from distance D when
        # max(|x|, |y|) <= (D - rel . d) * tan_half
        dist = float(np.max(np.maximum(np.abs(rel @ side), np.abs(rel @ up)) / tan_half + rel @ d))
        dist = max(dist, 1e-30, float(np.linalg.norm(rel, axis=1).max()) * 1.01)  # the eye stays outside
        return cls(centre + d * dist, centre, np.array([0.0, 1.0, 0.0]), fov_y)

    def view_matrix(self) -> np.ndarray:
        f = self.target - self.eye
        f = f / np.linalg.norm(f)
        s = np.cross(f, self.up)
        s /= np.linalg.norm(s)
        u = np.cross(s, f)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = s, u, -f
        m[:3, 3] = -m[:3, :3] @ self.eye
        return m

    def near_far(self, bounds: ArrayLike) -> tuple[float, float]:
        lo, hi = np.asarray(bounds, dtype=np.float64)
        centre, radius = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2
        dist = np.linalg.norm(centre - self.eye)
        far = dist + radius * 1.01 + 1e-30
        near = max(dist - radius * 1.01, far * 1e-4)  # keeps depth precision when the eye is inside
        return float(near), float(far)

    def projection_matrix(self, aspect: float, near: float, far: float) -> np.ndarray:
        t = 1.0 / np.tan(np.radians(self.fov_y) / 2)
        m = np.zeros((4, 4))
        m[0, 0], m[1, 1] = t / aspect, t
        m[2, 2] = (far + near) / (near - far)
        m[2, 3] = 2 * far * near / (near - far)
        m[3, 2] = -1.0
        return m

    def view_projection(self, aspect: float, bounds: np.ndarray) -> np.ndarray:
        near, far = self.near_far(bounds)
        m: np.ndarray = self.projection_matrix(aspect, near, far) @ self.view_matrix()
        return m
