"""Turntable frames: the camera of frame i of n, and the file name it is written under.
Shared by the render command's --turntable and both engines of render.py batch."""

from __future__ import annotations

import time
from pathlib import Path

from polarbump_gl.cli.outputs import guard_inputs, output_path
from polarbump_gl.cli.scene_args import make_renderer
from polarbump_gl.errors import InputError
from polarbump_gl.formats.output.frame import save_frame
from polarbump_gl.formats.output.png_queue import PngQueue
from polarbump_gl.progress import Progress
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


def render_frame(
    renderer, scene, method, size, filter: str, index: int | None = None, frames: int = 1, samples: int = 1
):
    """One frame, `scene` or its turntable frame `index` of `frames`, drawn with `method`: the
    render command's turntable and both batch engines render through this."""
    if index is not None:
        scene = scene.with_(camera=turntable_camera(scene.camera, index, frames))
    return renderer.render(scene, method, size, filter, samples=samples)


def check_turntable(n) -> int:
    if n is None or not 1 <= int(n) <= 100000:
        raise InputError("--turntable", f"expected a number of frames from 1 to 100000, got {n}")
    return int(n)


def render_turntable(args, scene, methods) -> int:
    """The render command's --turntable N: N frames per method, in this process."""

    n = check_turntable(args.turntable)
    many = len(methods) > 1
    jobs = []
    for m in methods:
        png = output_path(args.output, scene.name, m.name, many)
        npy = output_path(args.save_float, scene.name, m.name, many, ".npy") if args.save_float else None
        for i in range(n):
            jobs.append((m, i, frame_path(png, i, n), frame_path(npy, i, n) if npy else None))
    guard_inputs(
        [j[2] for j in jobs] + [j[3] for j in jobs if j[3]],
        [args.mesh, args.normal_map, getattr(args, "height_map", None)],
    )
    renderer = make_renderer(args)
    progress = Progress(len(jobs), "frames")
    start = time.perf_counter()
    with PngQueue() as queue:  # frame i's PNG written while frame i + 1 renders
        for m, i, png, npy in jobs:
            frame = render_frame(renderer, scene, m, args.size, args.filter, i, n, args.samples)
            save_frame(frame, png, npy, args.background, queue.put)
            progress.update()
    for m in methods:
        first = [j[2] for j in jobs if j[0] is m]
        floats = [j[3] for j in jobs if j[0] is m and j[3]]
        also = f", {floats[0]} .. {floats[-1].name}" if floats else ""
        print(f"{m.name:<12} {n} frames  -> {first[0]} .. {first[-1].name}{also}")
    print(f"{len(jobs)} frames in {time.perf_counter() - start:.2f} s")
    return 0
