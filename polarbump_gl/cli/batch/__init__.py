"""render.py batch LIST.json: many scenes, methods and turntables from one description.

LIST.json is a list of items, or {"defaults": {...}, "items": [...]}; each item is a set of
render-command options without the leading dashes, and "defaults" applies to every item:

    {"defaults": {"size": "320x240", "method": "tbn,polar"},
     "items": [
       {"mesh": "models/duck.glb", "turntable": 36},
       {"scene": "torus", "method": "all", "name": "torus-all"},
       {"mesh": "wall.obj", "height-map": "wall_h.png", "bump-strength": 6, "eye": [0, 0, 3]}]}

Values are strings or numbers; a list is joined with commas (eye, target, light-dir, ...:
[-1, 1, 1] or "-1,1,1"); true sets a flag. "name" (default: the mesh's stem or the scene's
name) names the outputs OUT/NAME_METHOD.png, or OUT/NAME_METHOD_000.png ... with
"turntable". "output" instead gives the PNG path (relative to OUT; a folder when it ends in
/), with _METHOD added when there are several methods. Input
paths (mesh, normal-map, height-map) are relative to the JSON file.

Each frame is written to a temporary name and renamed, so a frame under its final name is
complete; --resume skips those it finds whole (cli/batch/resume.py), for a file can still be cut
by a crash before it reached the disk. An item that fails (a corrupt GLB, a bad option, a greyscale
normal map, ...) is reported at the end with its reason and the batch goes on; the exit code
is then 1. With --jobs J, J worker processes render, each with its own GL context; with
--engine ray, Ray actors do (cli/batch/engine_ray.py: on this machine or a cluster, the cluster extra).
Items are numbered from 1 in the report. The engines share one core (cli/batch/core.py).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from polarbump_gl.cli.batch.core import run_batch
from polarbump_gl.cli.batch.engine_local import LocalEngine
from polarbump_gl.cli.outputs import output_folder
from polarbump_gl.errors import InputError
from polarbump_gl.gl.context import BACKENDS


def ray_engine(args):
    """The Ray engine, imported only when asked for (Ray itself only when it runs)."""
    from polarbump_gl.cli.batch import engine_ray

    return engine_ray.ray_engine(args)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("list", type=Path, metavar="LIST.json", help="the batch description (see above)")
    p.add_argument("--out", type=Path, default=Path("out/batch"), help="output folder (default out/batch)")
    p.add_argument(
        "--jobs",
        "-j",
        type=int,
        default=1,
        metavar="J",
        help="worker processes, each with its own GL context (default 1)",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="skip frames already written whole (a PNG of the item's size) under their final name",
    )
    p.add_argument(
        "--threads",
        type=int,
        metavar="T",
        help="llvmpipe threads per worker (LP_NUM_THREADS; default Mesa's, one per core)",
    )
    p.add_argument("--backend", choices=BACKENDS, default="auto", help="GL backend of every worker (default auto)")
    p.add_argument(
        "--engine",
        choices=("local", "ray"),
        default="local",
        help="local: this process or a pool of --jobs processes (default); ray: Ray actors (the cluster extra)",
    )
    p.add_argument(
        "--address", metavar="ADDR", help="with --engine ray: an existing Ray cluster (default: start one here)"
    )
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="with --engine ray: actors, each with one GL context (default one per GPU, else one per CPU)",
    )


def run(args) -> int:
    if args.jobs < 1:
        raise InputError("--jobs", f"expected at least 1, got {args.jobs}")
    output_folder(args.out, create=False)  # a file standing there is one line, before any item
    engine, how = (
        LocalEngine(args.jobs, args.backend, args.threads),
        f"with {args.jobs} job{'s' if args.jobs > 1 else ''}",
    )
    if args.engine == "ray":
        engine, how = ray_engine(args), "on Ray"
    elif args.address is not None or args.workers is not None:
        raise InputError("--address/--workers", "only for --engine ray (the local engine takes --jobs)")
    start = time.perf_counter()
    items, written, skipped = run_batch(args.list, args.out, engine, args.resume)
    seconds = time.perf_counter() - start
    print(f"{written} frames written, {skipped} skipped (already complete) in {seconds:.2f} s {how} -> {args.out}")
    bad = [it for it in items if it.error is not None]
    for it in bad:
        print(f"render.py batch: failed: {it.label}: {it.error}", file=sys.stderr)
    if bad:
        print(f"render.py batch: {len(bad)} of {len(items)} items failed", file=sys.stderr)
    return 1 if bad else 0
