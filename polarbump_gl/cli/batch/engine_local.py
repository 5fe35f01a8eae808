"""The local engine of render.py batch: the frames rendered in this process (--jobs 1) or by a
pool of --jobs spawned processes, each with its own GL context."""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import threading
import time

from polarbump_gl.cli.batch.core import Result, SceneCache, captured_warnings, describe_error, set_llvmpipe_threads
from polarbump_gl.cli.batch.plan import Task
from polarbump_gl.cli.scene_args import scene_from_args
from polarbump_gl.cli.turntable import render_frame
from polarbump_gl.formats.output.frame import save_frame
from polarbump_gl.gl.renderer import Renderer

# one per process: the pool's workers, or this process with --jobs 1
_STATE: dict = {"renderer": None, "backend": "auto", "items": {}, "scenes": SceneCache()}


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
    set_llvmpipe_threads(threads)
    keep = _STATE["renderer"] if _STATE["backend"] == backend else None  # one context per process
    _STATE.update(renderer=keep, backend=backend, items=items, scenes=SceneCache())


def _render_task(task: Task) -> Result:
    with captured_warnings() as said:
        try:
            if _STATE["renderer"] is None:
                _STATE["renderer"] = Renderer(backend=_STATE["backend"])
            args = _STATE["items"][task.item]
            scene = _STATE["scenes"].get(task.item, lambda: scene_from_args(args))
            frame = render_frame(
                _STATE["renderer"], scene, task.method, args.size, args.filter, task.frame, task.frames, args.samples
            )
            save_frame(frame, task.png, task.npy, args.background)
            error = None
        except Exception as err:  # a failed item must not stop the batch; report what it was
            error = describe_error(err)
    return Result(task, error, said)


class LocalEngine:
    def __init__(self, jobs: int = 1, backend: str = "auto", threads: int | None = None):
        self.jobs, self.backend, self.threads = jobs, backend, threads

    def run(self, tasks: list[Task], arg_map: dict, collect) -> None:
        if self.jobs <= 1:
            _init_worker(self.backend, arg_map, self.threads)
            for t in tasks:
                collect(_render_task(t))
            return
        spawn = multiprocessing.get_context("spawn")  # never fork a process that may hold a GL context
        with spawn.Pool(self.jobs, _init_worker, (self.backend, arg_map, self.threads, os.getpid())) as pool:
            for result in pool.imap_unordered(_render_task, tasks, chunksize=1):
                collect(result)
