"""Turntable frames: the camera of frame i of n, and the file name it is written under.
Shared by the render command's --turntable and both engines of render.py batch."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.scene.camera import Camera
from polarbump_gl.vectors import rotation


def turntable_camera(camera, index: int, frames: int):
    """`camera` with its eye turned index/frames of a full turn about camera.up, round the target."""

    rot = rotation(camera.up, 360.0 * index / frames)
    return Camera(camera.target + rot @ (camera.eye - camera.target), camera.target, camera.up, camera.fov_y)


def frame_digits(frames: int) -> int:
    return max(3, len(str(frames - 1)))


def frame_path(path: Path, index: int | None, frames: int) -> Path:
    """path, or path with _INDEX (zero-padded) before the suffix for a turntable frame."""
    if index is None:
        return path
    return path.with_name(f"{path.stem}_{index:0{frame_digits(frames)}d}{path.suffix}")


def check_turntable(n) -> int:
    if n is None or not 1 <= int(n) <= 100000:
        raise InputError("--turntable", f"expected a number of frames from 1 to 100000, got {n}")
    return int(n)
