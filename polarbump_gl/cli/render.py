"""The render command: each method's frame to PNG (and .npy), and the difference heatmaps."""

from __future__ import annotations

import logging

import numpy as np

from polarbump_gl.cli.outputs import guard_inputs, output_path
from polarbump_gl.cli.scene_args import make_renderer, scene_from_args
from polarbump_gl.cli.turntable import render_turntable
from polarbump_gl.errors import InputError
from polarbump_gl.formats.output.frame import save_frame
from polarbump_gl.formats.output.heatmap import heatmap
from polarbump_gl.formats.output.png_queue import PngQueue
from polarbump_gl.methods.registry import parse_methods

log = logging.getLogger("polarbump_gl")


def run_render(args) -> int:
    methods = parse_methods(args.method)
    scene = scene_from_args(args)
    if args.turntable is not None:
        if getattr(args, "time", False):
            raise InputError("--time", "does not apply with --turntable (its frames are written, not timed)")
        return render_turntable(args, scene, methods)
    many = len(methods) > 1
    pngs = [output_path(args.output, scene.name, m.name, many) for m in methods]
    floats = [
        output_path(args.save_float, scene.name, m.name, many, ".npy") if args.save_float else None for m in methods
    ]
    guard_inputs(pngs + [f for f in floats if f], [args.mesh, args.normal_map, args.height_map])
    renderer = make_renderer(args)
    with PngQueue() as queue:  # each PNG written while the next frame renders
        frames, srgb = _render_methods(args, renderer, scene, methods, pngs, floats, queue)
        if not any(f.mask.any() for f in frames.values()):
            log.warning(
                "no pixel of %s is in view: the frames are background only (check --eye, --target, --fov)", scene.name
            )
        elif many:
            _write_differences(methods, frames, srgb, pngs, queue)
    return 0


def _render_methods(args, renderer, scene, methods, pngs, floats, queue) -> tuple[dict, dict]:
    """Each method's frame, written; (frames, the 8-bit pixels written, reused for the difference)."""
    frames, srgb = {}, {}
    steady = getattr(args, "time", False)
    what = "steady frame (draw + finish)" if steady else "first frame (compile, upload, draw)"
    for m, png, npy in zip(methods, pngs, floats):
        if steady:  # a warm-up frame compiles and uploads, so the timed one is a steady one
            renderer.render(scene, m, args.size, args.filter, samples=args.samples)
        frame = renderer.render(scene, m, args.size, args.filter, samples=args.samples)
        frames[m.name] = frame
        srgb[m.name] = save_frame(frame, png, npy, args.background, queue.put)
        also = f", {npy}" if npy else ""  # every path written is said
        print(f"{m.name:<12} {frame.seconds * 1e3:8.2f} ms  {what}  {args.size[0]}x{args.size[1]}  -> {png}{also}")
    return frames, srgb


def _write_differences(methods, frames, srgb, pngs, queue) -> None:
    """Every method against the first: the figures printed, the heatmap written."""
    ref_name = methods[0].name
    ref = frames[ref_name]
    for m in methods[1:]:
        both = ref.mask & frames[m.name].mask
        # the 8-bit difference, largest channel; compared only where both are covered
        diff = np.abs(srgb[m.name].astype(int) - srgb[ref_name].astype(int)).max(axis=2)
        d = diff[both]
        print(
            f"{m.name} vs {ref_name}: max {d.max()} levels, mean {d.mean():.3f} levels over {both.sum()} "
            "covered pixels (8-bit sRGB)"
        )
        suffix = "_diff" if len(methods) == 2 else f"_diff_{m.name}"
        path = pngs[0].with_name(pngs[0].name.replace(f"_{ref_name}", suffix))
        vmax = max(float(d.max()), 1.0)
        title = f"|{m.name} - {ref_name}|, 8-bit sRGB levels"
        queue.put(path, heatmap(np.where(both, diff, 0), both, vmax, title, "levels"))
        print(f"{'':<12} difference heatmap -> {path}")
