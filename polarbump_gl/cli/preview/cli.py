"""render.py preview's arguments and its run (the user's help is the package's docstring)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from polarbump_gl.cli import options
from polarbump_gl.cli.outputs import guard_inputs, output_folder
from polarbump_gl.cli.preview.script import load_script
from polarbump_gl.cli.preview.window import Preview, open_window
from polarbump_gl.cli.scene_args import scene_from_args
from polarbump_gl.errors import InputError
from polarbump_gl.gl.context import describe
from polarbump_gl.methods.registry import get_method


def add_arguments(p) -> None:
    options.add_scene_args(p, own_context=False)  # the window brings its own OpenGL context
    w = p.add_argument_group("preview")
    w.add_argument("--method", default="tbn", help="the method shown first (default tbn; keys switch it)")
    w.add_argument(
        "--background",
        type=options.rgb01,
        default=np.array([0.12, 0.12, 0.14]),
        metavar="R,G,B",
        help="background colour, sRGB 0..1 (default 0.12,0.12,0.14)",
    )
    w.add_argument(
        "--diff-max",
        type=options.positive,
        default=32.0,
        metavar="LEVELS",
        help="the difference view's brightest colour, in 8-bit sRGB levels (default 32)",
    )
    w.add_argument(
        "--samples",
        type=int,
        choices=(1, 2, 4, 8),
        default=1,
        metavar="N",
        help="MSAA samples of the plain view (default 1; the difference view takes one, as compare does)",
    )
    w.add_argument("--frames", type=int, metavar="N", help="draw N frames, then exit")
    w.add_argument("--script", type=Path, metavar="FILE.json", help="replay timed key and mouse events")
    w.add_argument("--screenshot", type=Path, metavar="FILE.png", help="save the last frame on exit")
    w.add_argument(
        "--shots",
        type=Path,
        default=Path("out"),
        metavar="DIR",
        help="where the S key saves screenshots (default out/)",
    )


def run(args) -> int:
    if args.frames is not None and args.frames < 1:
        raise InputError("--frames", "must be at least 1")
    args.method = get_method(args.method).name  # a bad name fails before the window opens
    events = load_script(args.script, args.frames) if args.script else []
    output_folder(args.shots, create=False)  # where S and scripted screenshots go
    if args.screenshot:
        guard_inputs([args.screenshot], [args.mesh, args.normal_map])
    scene = scene_from_args(args)
    wnd = open_window(args.size, f"polarbump preview: {scene.name}")
    view = None
    try:
        view = Preview(wnd, scene, args)
        if args.verbose:
            print(f"OpenGL {describe(wnd.ctx)}")
        print(
            f"preview: {scene.name}, methods "
            + " ".join(f"{i + 1}={m.name}" for i, m in enumerate(view.methods[:9]))
            + "; H for help, Esc to quit"
        )
        view.loop(args.frames, events)
        print(f"preview: {view.frames} frames, last: {view.status()}")
        if args.screenshot and not view.gone:
            view.draw()  # the back buffer is undefined after a swap: draw the last frame again
            view.save_shot(args.screenshot)
    finally:
        if view is None or not view.gone:
            wnd.close()
        wnd.destroy()
    return 0
