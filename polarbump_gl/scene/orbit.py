"""Camera orbit, zoom and light turning for the preview: plain NumPy, no window needed.

Each function returns a new value and leaves its input alone, so the preview's state is
the starting Camera and light plus what the user did, and a test can replay the same moves
offscreen and compare frames.
"""

from __future__ import annotations

import numpy as np

from polarbump_gl.scene.camera import Camera
from polarbump_gl.vectors import rotation

MAX_ELEVATION = 89.0  # degrees from the horizon; stops short of the up axis (Camera rejects up || view)


def rotate(v: np.ndarray, axis: np.ndarray, degrees: float) -> np.ndarray:
    """Rodrigues: `v` turned by `degrees` about `axis` (right-handed)."""
    turned: np.ndarray = rotation(axis, degrees) @ np.asarray(v, dtype=np.float64)  # matmul's type is Any to mypy 2.5
    return turned


def view_axes(camera: Camera) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(right, up, back) unit vectors of the view, as Camera.view_matrix builds them."""
    m = camera.view_matrix()
    return m[0, :3].copy(), m[1, :3].copy(), m[2, :3].copy()


def elevation(camera: Camera) -> float:
    """Degrees of the eye above the plane through the target perpendicular to camera.up."""
    o = camera.eye - camera.target
    up = camera.up / np.linalg.norm(camera.up)
    return float(np.degrees(np.arcsin(np.clip(np.dot(o, up) / np.linalg.norm(o), -1.0, 1.0))))


def orbit(camera: Camera, yaw: float, pitch: float) -> Camera:
    """Move the eye around the target: `yaw` degrees about camera.up (positive: the eye
    moves to its right), then `pitch` degrees up over the target, the elevation clamped
    to +-MAX_ELEVATION. Distance, target, up and field of view are kept."""
    up = camera.up / np.linalg.norm(camera.up)
    o = rotate(camera.eye - camera.target, up, yaw)
    e0 = float(np.degrees(np.arcsin(np.clip(np.dot(o, up) / np.linalg.norm(o), -1.0, 1.0))))
    e1 = float(np.clip(e0 + pitch, -MAX_ELEVATION, MAX_ELEVATION))
    if e1 != e0:
        right = np.cross(up, o)  # turning o about up x o by a negative angle lifts it towards up
        if np.linalg.norm(right) > 0:
            o = rotate(o, right, -(e1 - e0))
    return Camera(camera.target + o, camera.target, camera.up, camera.fov_y)


def zoom(camera: Camera, factor: float, min_distance: float, max_distance: float) -> Camera:
    """Scale the eye's distance to the target by `factor`, clamped to [min, max]."""
    o = camera.eye - camera.target
    d = float(np.clip(np.linalg.norm(o) * factor, min_distance, max_distance))
    return Camera(camera.target + o / np.linalg.norm(o) * d, camera.target, camera.up, camera.fov_y)


def turn_light(direction: np.ndarray, camera: Camera, right: float, up: float) -> np.ndarray:
    """The light direction turned as seen through `camera`: `right` degrees towards the
    screen's right (about the view's up axis), `up` degrees towards the screen's top."""
    s, u, _ = view_axes(camera)
    d = rotate(direction, u, right)  # about +up, positive turns back (towards the viewer) into +right
    d = rotate(d, s, -up)  # about +right, negative turns back into +up
    unit: np.ndarray = d / np.linalg.norm(d)
    return unit
