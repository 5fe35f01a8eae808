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
complete; --resume skips those it finds whole (cli/batch_resume.py), for a file can still be cut
by a crash before it reached the disk. An item that fails (a corrupt GLB, a bad option, a greyscale
normal map, ...) is reported at the end with its reason and the batch goes on; the exit code
is then 1. With --jobs J, J worker processes render, each with its own GL context; with
--engine ray, Ray actors do (cli/batch_ray.py: on this machine or a cluster, the cluster extra).
"""

from __future__ import annotations

import argparse
import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
import types
from dataclasses import dataclass
from pathlib import Path

from polarbump_gl.cli.batch_ray import RayEngine, ray_engine
from polarbump_gl.cli.batch_resume import frame_complete
from polarbump_gl.cli.options import build_render_parser
from polarbump_gl.cli.outputs import output_folder, output_path
from polarbump_gl.cli.scene_args import scene_from_args
from polarbump_gl.cli.turntable import check_turntable, frame_path, turntable_camera
from polarbump_gl.errors import InputError, PolarbumpError
from polarbump_gl.formats.files import parse_json, read_input
from polarbump_gl.formats.image import save_frame
from polarbump_gl.formats.schema import ANY, BOOL, NULL, NUM, STR, ListOf, MapOf, Obj, OneOf, validate
from polarbump_gl.gl.context import BACKENDS
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.methods.registry import parse_methods
from polarbump_gl.progress import Progress

PATH_KEYS = ("mesh", "normal-map", "height-map")  # relative to the JSON file
OUT_KEYS = ("output", "save-float")  # relative to --out
NOT_ITEM_KEYS = ("help", "h")  # argparse would print the help and exit


# -- the batch description ---------------------------------------------------------------
@dataclass
class Item:
    index: int
    label: str  # what the report calls it
    args: object = None  # the parsed render options
    name: str = ""
    error: str | None = None


@dataclass
class Task:
    item: int
    method: str
    frame: int | None
    frames: int
    png: Path
    npy: Path | None


def _raise_usage(self, message):
    raise InputError("options", message)


def item_parser():

    p = build_render_parser()
    p.error = types.MethodType(_raise_usage, p)  # a bad option fails the item, not the batch
    return p


def item_argv(options: dict, base: Path, out: Path) -> list[str]:
    argv = []
    for key, value in options.items():
        if key == "name":
            continue
        flag = str(key).replace("_", "-")
        if flag.lstrip("-") in NOT_ITEM_KEYS:
            raise InputError("options", f'"{key}" is not a render option an item can set')
        if value is False or value is None:
            continue
        if value is True:
            argv.append(f"--{flag}")
            continue
        if isinstance(value, list):
            value = ",".join(str(v) for v in value)
        text = str(value)
        if flag in PATH_KEYS:
            text = os.path.join(base, text)
        elif flag in OUT_KEYS:
            text = os.path.join(out, text)  # a string join keeps a trailing / (a folder)
        argv.append(f"--{flag}={text}")  # one token: a value such as -1,1,1 is not taken for an option
    return argv


# A batch list, declared once (formats/schema.py). An item's keys are render options, declared by
# the render parser (options.py), which refuses unknown ones for that item alone; their values are
# scalars or lists of scalars (joined with commas), never objects.
OPTION_VALUE = OneOf(STR, NUM, BOOL, NULL, ListOf(OneOf(STR, NUM)))
ITEM = MapOf(OPTION_VALUE)
LIST = OneOf(ListOf(ANY), Obj({"defaults?": ITEM, "items": ListOf(ANY)}, extra=False))


def read_list(path: Path) -> tuple[dict, list]:
    doc = parse_json(read_input(path, "batch list"), path)  # a regular file, bounded in size and depth
    if not isinstance(doc, (list, dict)):
        raise InputError(path, 'expected a list of items or {"defaults": {...}, "items": [...]}')
    validate(doc, LIST, path)
    if isinstance(doc, list):
        doc = {"items": doc}
    return doc.get("defaults", {}), doc["items"]


def plan(list_path: Path, out: Path, resume: bool) -> tuple[list[Item], list[Task], int]:
    """Items (failed ones carry their reason), the frames to render, and how many were skipped."""

    defaults, raw = read_list(list_path)
    parser = item_parser()
    items, tasks, skipped, owners = [], [], 0, {}
    for k, options in enumerate(raw):
        label = f"item {k}"
        if not isinstance(options, dict):
            items.append(Item(k, label, error="an item must be a JSON object of options"))
            continue
        try:
            validate(options, ITEM, list_path, ("items", k))  # a bad value fails this item alone
        except InputError as err:
            items.append(Item(k, label, error=str(err)))
            continue
        merged = {**defaults, **options}
        src = merged.get("mesh") or merged.get("scene") or "default scene"
        item = Item(k, f"{label} ({merged.get('name') or src})")
        items.append(item)
        try:
            args = parser.parse_args(item_argv(merged, list_path.parent, out))
            methods = parse_methods(args.method)
            frames = check_turntable(args.turntable) if args.turntable is not None else 1
            name = str(merged.get("name") or (Path(args.mesh).stem if args.mesh else args.scene or "default"))
            many = len(methods) > 1
            mine = []
            for m in methods:
                png = output_path(args.output, name, m.name, many)
                png = png if args.output is not None else out / png.name
                npy = output_path(args.save_float, name, m.name, many, ".npy") if args.save_float else None
                for i in range(frames) if args.turntable is not None else [None]:
                    mine.append(
                        Task(
                            k,
                            m.name,
                            i,
                            frames,
                            frame_path(png, i, frames),
                            frame_path(npy, i, frames) if npy else None,
                        )
                    )
            for t in mine:
                for p in (t.png, t.npy):
                    if p is not None and p.resolve() in owners:
                        raise InputError(
                            p, f'also written by item {owners[p.resolve()]}; give this item its own "name" or "output"'
                        )
            for t in mine:
                for p in (t.png, t.npy):
                    if p is not None:
                        owners[p.resolve()] = k
        except PolarbumpError as err:
            item.error = str(err)
            continue
        item.args, item.name = args, name
        for t in mine:
            if resume and frame_complete(t.png, t.npy, args.size):
                skipped += 1
            else:
                tasks.append(t)
    return items, tasks, skipped


# -- workers ------------------------------------------------------------------------------
_STATE: dict = {"renderer": None, "backend": "auto", "items": {}, "scenes": {}}


def _exit_with_parent(parent: int) -> None:
    """A worker whose parent died (SIGKILL, say) exits at once and quietly: nothing can take
    its results, and the pool's plumbing would print a traceback on the closed pipe."""
    try:
        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG (Linux)
    except (OSError, AttributeError):
        pass

    def watch():
        while os.getppid() == parent:
            time.sleep(0.2)
        os._exit(0)

    if os.getppid() != parent:
        os._exit(0)
    threading.Thread(target=watch, daemon=True).start()


def _init_worker(backend: str, items: dict, threads: int | None, parent: int | None = None) -> None:
    if parent is not None:
        _exit_with_parent(parent)
    if threads and "LP_NUM_THREADS" not in os.environ:
        os.environ["LP_NUM_THREADS"] = str(threads)  # read by llvmpipe when the context is made
    keep = _STATE["renderer"] if _STATE["backend"] == backend else None  # one context per process
    _STATE.update(renderer=keep, backend=backend, items=items, scenes={})


def _scene(item: int):
    """The item's scene, built once per worker; a failure is kept so later frames fail fast."""

    cache = _STATE["scenes"]
    if item not in cache:
        if len(cache) >= 2:
            cache.pop(next(iter(cache)))
        try:
            cache[item] = scene_from_args(_STATE["items"][item])
        except PolarbumpError as err:
            cache[item] = err
    hit = cache[item]
    if isinstance(hit, Exception):
        raise hit
    return hit


def _render_task(task: Task) -> tuple[Task, str | None]:

    try:
        if _STATE["renderer"] is None:
            _STATE["renderer"] = Renderer(backend=_STATE["backend"])
        args = _STATE["items"][task.item]
        scene = _scene(task.item)
        if task.frame is not None:
            scene = scene.with_(camera=turntable_camera(scene.camera, task.frame, task.frames))
        frame = _STATE["renderer"].render(scene, task.method, args.size, args.filter)
        save_frame(frame, task.png, task.npy, args.background)
        return task, None
    except PolarbumpError as err:
        return task, str(err)
    except Exception as err:  # a failed item must not stop the batch; report what it was
        return task, f"{type(err).__name__}: {err}"


def run_batch(
    list_path: Path,
    out: Path,
    jobs: int = 1,
    resume: bool = False,
    backend: str = "auto",
    threads: int | None = None,
    stream=None,
    engine: RayEngine | None = None,
) -> tuple[list[Item], int, int]:
    """Render everything; returns (items, frames written, frames skipped). With `engine` (a
    RayEngine) the frames are rendered on Ray instead of in this process or a local pool."""
    items, tasks, skipped = plan(Path(list_path), Path(out), resume)
    arg_map = {it.index: it.args for it in items if it.error is None}
    failed: dict[int, str] = {}
    written = 0
    progress = Progress(len(tasks), "frames", stream=stream)

    def collect(result):
        nonlocal written
        task, error = result
        if error is None:
            written += 1
        else:
            failed.setdefault(task.item, error)
        progress.update()

    if tasks and engine is not None:
        engine.run(tasks, arg_map, collect)
    elif tasks and jobs <= 1:
        _init_worker(backend, arg_map, threads)
        for t in tasks:
            collect(_render_task(t))
    elif tasks:
        spawn = multiprocessing.get_context("spawn")  # never fork a process that may hold a GL context
        with spawn.Pool(jobs, _init_worker, (backend, arg_map, threads, os.getpid())) as pool:
            for result in pool.imap_unordered(_render_task, tasks, chunksize=1):
                collect(result)
    for it in items:
        if it.error is None and it.index in failed:
            it.error = failed[it.index]
    return items, written, skipped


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
    engine, how = None, f"with {args.jobs} job{'s' if args.jobs > 1 else ''}"
    if args.engine == "ray":
        engine, how = ray_engine(args), "on Ray"
    elif args.address is not None or args.workers is not None:
        raise InputError("--address/--workers", "only for --engine ray (the local engine takes --jobs)")
    start = time.perf_counter()
    items, written, skipped = run_batch(
        args.list, args.out, args.jobs, args.resume, args.backend, args.threads, engine=engine
    )
    seconds = time.perf_counter() - start
    print(f"{written} frames written, {skipped} skipped (already complete) in {seconds:.2f} s {how} -> {args.out}")
    bad = [it for it in items if it.error is not None]
    for it in bad:
        print(f"render.py batch: failed: {it.label}: {it.error}", file=sys.stderr)
    if bad:
        print(f"render.py batch: {len(bad)} of {len(items)} items failed", file=sys.stderr)
    return 1 if bad else 0
