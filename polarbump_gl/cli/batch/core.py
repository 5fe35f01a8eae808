"""What both batch engines share: the scene cache, llvmpipe's thread count, the one-line reason
a frame failed, the warnings workers hand back, and run_batch, which plans the frames, gives
them to an engine and gathers the per-item report. An engine is an object with
run(tasks, arg_map, collect), calling collect(Result) once per task (engine_local.py,
engine_ray.py)."""

from __future__ import annotations

import logging
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from polarbump_gl import budget
from polarbump_gl.cli.batch.plan import Item, Task, plan
from polarbump_gl.errors import PolarbumpError
from polarbump_gl.progress import Progress

log = logging.getLogger("polarbump_gl")


@dataclass
class Result:
    task: Task
    error: str | None = None  # the reason the frame failed, one line
    warnings: list[str] = field(default_factory=list)  # what the worker would have logged


def describe_error(err: BaseException) -> str:
    """The one line a failed frame is reported with, whichever engine rendered it."""
    if isinstance(err, MemoryError):  # outside every Stage (which names its own)
        err = budget.out_of_memory(None)
    return str(err) if isinstance(err, PolarbumpError) else f"{type(err).__name__}: {err}"


def set_llvmpipe_threads(threads: int | None) -> None:
    """LP_NUM_THREADS for this process's GL context, unless the user set it; llvmpipe reads it
    when the context is made, so call this first."""
    if threads and "LP_NUM_THREADS" not in os.environ:
        os.environ["LP_NUM_THREADS"] = str(threads)


class SceneCache:
    """Scenes by item number, built once each and the last `keep` of them held (None: all, until
    dropped). A failure is held too, so an item's later frames fail fast with the same reason."""

    def __init__(self, keep: int | None = 2):
        self.keep = keep
        self._held: dict = {}

    def get(self, item: int, build: Callable):
        if item not in self._held:
            if self.keep is not None and len(self._held) >= self.keep:
                self._held.pop(next(iter(self._held)))
            try:
                self._held[item] = build()
            except Exception as err:
                self._held[item] = err
        hit = self._held[item]
        if isinstance(hit, Exception):
            raise hit
        return hit

    def drop(self, item: int) -> None:
        self._held.pop(item, None)


class _Keep(logging.Handler):
    def __init__(self, into: list[str]):
        super().__init__(logging.WARNING)
        self.into = into

    def emit(self, record: logging.LogRecord) -> None:
        self.into.append(record.getMessage())


def _as_log(message, category, filename, lineno, file=None, line=None) -> None:
    log.warning("%s", message)


class captured_warnings:
    """with captured_warnings() as said: the package's log warnings, and Python warnings from
    the libraries (Pillow on a truncated file, say), go into the list `said` instead of stderr,
    for the driver to print once with its own prefix (a spawned worker's logging is not set up:
    it would print them bare, once per worker). As cli/entry.py does, NumPy's RuntimeWarnings
    are left out: what they lead to is checked."""

    def __enter__(self) -> list[str]:
        self.said: list[str] = []
        self.handler = _Keep(self.said)
        self.propagate = log.propagate
        log.addHandler(self.handler)
        log.propagate = False
        self.python_warnings = warnings.catch_warnings()
        self.python_warnings.__enter__()
        warnings.showwarning = _as_log
        warnings.simplefilter("ignore", RuntimeWarning)
        return self.said

    def __exit__(self, *exc) -> None:
        self.python_warnings.__exit__(*exc)
        log.removeHandler(self.handler)
        log.propagate = self.propagate


def run_batch(list_path: Path, out: Path, engine, resume: bool = False, stream=None) -> tuple[list[Item], int, int]:
    """Render everything with `engine` (engine_local.LocalEngine or engine_ray.RayEngine);
    returns (items, frames written, frames skipped)."""
    items, tasks, skipped = plan(Path(list_path), Path(out), resume)
    arg_map = {it.index: it.args for it in items if it.error is None}
    failed: dict[int, str] = {}
    said: set[str] = set()
    written = 0
    progress = Progress(len(tasks), "frames", stream=stream)

    def collect(result: Result) -> None:
        nonlocal written
        for text in result.warnings:
            if text not in said:  # every worker that builds the item's scene says it
                said.add(text)
                log.warning("%s", text)
        if result.error is None:
            written += 1
        else:
            failed.setdefault(result.task.item, result.error)
        progress.update()

    if tasks:
        engine.run(tasks, arg_map, collect)
    for it in items:
        if it.error is None and it.index in failed:
            it.error = failed[it.index]
    return items, written, skipped
