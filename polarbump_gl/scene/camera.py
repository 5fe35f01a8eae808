"""Camera: a pinhole look-at camera; near/far come from the scene bounds.

Every quantity the GPU gets is checked where it is made, not only the inputs: the eye and target
(their difference is squared in float32 to normalise the view vector), the distance between them,
the depth range and the projection itself, so no eye or mesh reaches a division by zero or a
matrix float32 cannot hold; what cannot be drawn is a one-line error naming the value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from polarbump_gl.errors import InputError

# The eye, target and every derived position stay within this: the shaders square eye - position
# in float32 (max 3.4e38, so |x| < 1.8e19), and vertex coordinates stop at 1e18
# (formats/sources.py), so eye - position stays below 1.1e19.
MAX_EYE = 1e19
# Where the mesh is this much smaller than its distance, near and far are widened to this
# fraction of far apart: a relative gap float32 depth holds (eps 1.2e-7), and one that keeps the
# projection's 2 far near / (near - far) within 2000 far.
MIN_DEPTH_GAP = 1e-3
F32_SAFE = 1e38  # a clip coordinate the GPU computes, below float32's 3.4e38


class CameraError(InputError, ValueError):
    """A camera (or its framing of a mesh) the GPU's float32 cannot draw: one line naming the value.
    A ValueError too, as the camera's other checks are."""

    def __init__(self, problem: str) -> None:
        super().__init__("camera", problem)


def _vec(v: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:.3g}" for x in v) + ")"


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
        for name, v in (("target", self.target), ("eye", self.eye)):  # the target first: --target moves the eye with it
            if not np.isfinite(v).all() or np.abs(v).max(initial=0.0) > MAX_EYE:
                raise CameraError(
                    f"{name} {_vec(v)} is beyond {MAX_EYE:g}, the limit of a position on the GPU "
                    "(float32 squares the view vector)"
                )
        f = self.target - self.eye
        dist = float(np.linalg.norm(f))
        if not (np.isfinite(f).all() and dist > 0):
            raise ValueError("camera eye and target must differ")
        if dist <= 1e-6 * float(np.abs(self.eye).max()):  # float32 cannot tell them apart (eps 1.2e-7)
            raise CameraError(
                f"eye {_vec(self.eye)} and target are {dist:.3g} apart: too close for float32 at that distance "
                "from the origin"
            )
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
        if not np.isfinite(dist) or np.abs(centre + d * dist).max() > MAX_EYE:
            raise CameraError(
                f"framing a mesh {float(np.ptp(p, axis=0).max()):.3g} across at fov {fov_y:g} puts the eye "
                f"{dist:.3g} from its centre, beyond {MAX_EYE:g} (float32 on the GPU)"
            )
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
        dist = float(np.linalg.norm(centre - self.eye))
        far = dist + radius * 1.01 + 1e-30
        near = max(dist - radius * 1.01, far * 1e-4)  # keeps depth precision when the eye is inside
        # a mesh far smaller than its distance (1e-30 across, 4 away): near would round to far.
        # Widening the range keeps the whole mesh inside it and a gap float32 depth can hold.
        near = min(near, far * (1.0 - MIN_DEPTH_GAP))
        if not (np.isfinite(far) and 0.0 < near < far):
            raise CameraError(
                f"eye {_vec(self.eye)} is {dist:.3g} from a mesh {2 * radius:.3g} across: "
                f"no depth range (near {near:.3g}, far {far:.3g}) float32 can hold"
            )
        return float(near), float(far)

    def projection_matrix(self, aspect: float, near: float, far: float) -> np.ndarray:
        if not (np.isfinite(far) and 0.0 < near < far and np.isfinite(aspect) and aspect > 0):
            raise CameraError(f"no projection for near {near:.3g}, far {far:.3g}, aspect {aspect:.3g}")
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
        # the largest clip coordinate the GPU computes for a point within the bounds, in float32
        reach = np.abs(m[:, :3]).sum(axis=1) * float(np.abs(bounds).max()) + np.abs(m[:, 3])
        if not reach.max() < F32_SAFE:  # NaN included
            raise CameraError(
                f"eye {_vec(self.eye)}: its projection reaches {float(reach.max()):.3g} on this mesh, "
                "beyond float32 on the GPU"
            )
        return m
