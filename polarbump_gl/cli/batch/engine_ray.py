"""The Ray engine of render.py batch (--engine ray): the same plan, file names, --resume and
per-item report as the local pool, with the frames rendered by Ray actors.

Who does what, so that workers need nothing from the driver's disk:
- the driver (the process running render.py batch) reads the inputs: it builds each item's
  scene once and puts it in Ray's object store;
- an actor holds one GL context for its life (num_gpus=1 where the cluster has GPUs, one CPU on
  llvmpipe), keeps the scenes of its last two items, renders (the turntable's camera too), and encodes the PNG (and .npy);
- the driver writes the returned bytes under a temporary name next to the final one and renames
  it (files.write_atomic): one writer per output folder, on its own disk, so a frame under its
  final name is whole, a frame retried after a worker died is written once, and no worker
  needs to see the output folder.

A worker that dies (killed, out of memory, a crashed GPU driver) is restarted by Ray
(RESTARTS times) and the frames it held go back in the queue (RETRIES times each); a frame
past that is reported as failed with the reason, and the batch goes on. The scheduling loop is
ours, not ray.util.ActorPool (Ray 2.61): ActorPool drops an actor for good at its first death,
even one Ray restarts, re-raises instead of re-queueing the frame, and queues one call per actor."""

from __future__ import annotations

import io
import os
import socket
import sys
import time
from collections import Counter, deque
from dataclasses import dataclass, field

import numpy as np
from PIL import Image

from polarbump_gl.cli.batch.core import Result, SceneCache, describe_error, set_llvmpipe_threads
from polarbump_gl.cli.scene_args import scene_from_args
from polarbump_gl.cli.turntable import render_frame
from polarbump_gl.errors import InputError, PolarbumpError
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.formats.output.frame import PNG_LEVEL, frame_srgb8
from polarbump_gl.gl.context import describe
from polarbump_gl.gl.renderer import Renderer

RESTARTS = 3  # times Ray restarts a dead worker (each restart makes a new GL context)
RETRIES = 2  # times a frame goes back in the queue after the worker rendering it died
DEPTH = 2  # frames queued per worker: one rendering, one waiting, so a worker never idles on the driver
READY_TIMEOUT = 300.0  # seconds to wait for the first worker (a cluster may have to scale up)
MISSING = "--engine ray needs Ray, which is not installed: pip install 'polarbump_gl[cluster]'"


def import_ray():
    try:
        import ray
    except ImportError:
        raise InputError("--engine", MISSING) from None
    return ray


def ray_engine(args) -> RayEngine:
    """The engine for render.py batch --engine ray; fails first, in one line, without Ray."""
    import_ray()
    if args.jobs != 1:
        raise InputError("--jobs", "is for the local engine; --engine ray takes --workers")
    if args.workers is not None and args.workers < 1:
        raise InputError("--workers", f"expected at least 1, got {args.workers}")
    return RayEngine(args.address, args.workers, args.backend, args.threads)


def check_reachable(address: str | None, timeout: float = 5.0) -> None:
    """One line at once for a HOST:PORT nobody listens on (Ray itself retries for minutes)."""
    if address in (None, "auto", "local"):
        return
    host, _, port = address.removeprefix("ray://").rpartition(":")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except ValueError:
        raise InputError("--address", f"expected HOST:PORT (or ray://HOST:PORT, auto), got {address!r}") from None
    except OSError as err:
        raise InputError("--address", f"cannot reach Ray at {host}:{port} ({err.strerror or err})") from None


def encode_png(pixels: np.ndarray) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(pixels).save(buf, format="PNG", compress_level=PNG_LEVEL)  # the bytes save_png writes
    return buf.getvalue()


def encode_npy(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.save(buf, array)
    return buf.getvalue()


class FrameWorker:
    """The body of a Ray actor: one GL context, made when the actor starts."""

    def __init__(self, backend: str = "auto", threads: int | None = None):
        import ray

        set_llvmpipe_threads(threads)
        gpus = ray.get_gpu_ids()
        if gpus and "GLCONTEXT_DEVICE_INDEX" not in os.environ:
            # EGL lists every GPU of the machine whatever CUDA_VISIBLE_DEVICES says; glcontext's EGL
            # backend opens the device this names, so each actor renders on the GPU Ray gave it
            # (assuming EGL lists the GPUs in CUDA's order, as NVIDIA's driver does)
            os.environ["GLCONTEXT_DEVICE_INDEX"] = str(int(gpus[0]))
        self.renderer = Renderer(backend=backend)
        self.scenes = SceneCache()

    def ready(self) -> tuple[int, str]:
        return os.getpid(), describe(self.renderer.ctx)

    def render(self, job: dict, boxed: list) -> tuple[bytes | None, bytes | None, str | None]:
        """(png, npy or None, None), or (None, None, the reason) when the frame failed."""
        import ray

        try:
            # boxed, so Ray hands over the ref, not a copy per call
            scene = self.scenes.get(job["item"], lambda: ray.get(boxed[0]))
            frame = render_frame(
                self.renderer,
                scene,
                job["method"],
                job["size"],
                job["filter"],
                job["frame"],
                job["frames"],
                job.get("samples", 1),
            )
            png = encode_png(frame_srgb8(frame, job["background"]))
            npy = encode_npy(frame.with_background(np.nan)) if job["npy"] else None
            return png, npy, None
        except Exception as err:  # a failed frame must not stop the batch; report what it was
            return None, None, describe_error(err)


@dataclass
class Stats:
    workers: int = 0  # the most that answered ready() at once
    started: int = 0  # actors asked for
    startup_s: float = 0.0  # ray.init (connect or start a local cluster) + the first worker ready
    deaths: int = 0
    retried: int = 0
    gl: str = ""
    pids: dict = field(default_factory=dict)  # actor number -> process id

    def answered(self, i: int, pid: int, gl: str, live: int, start: float) -> None:
        """Worker i answered ready() (again, after a restart); `live` of them are on the rota."""
        self.pids[i], self.gl, self.workers = pid, gl, max(self.workers, live)
        if not self.startup_s:
            self.startup_s = time.perf_counter() - start

    def summary(self) -> str:
        # a small batch can end before every worker asked for has answered: say so
        more = self.started - self.workers
        late = f"; {more} more still starting when the batch ended" if more > 0 else ""
        return (
            f"Ray: {self.workers} worker{'s' if self.workers > 1 else ''} ({self.gl}){late}, "
            f"ready {self.startup_s:.1f} s after start; {self.deaths} worker deaths, {self.retried} frames retried"
        )


def _job(task, args) -> dict:
    """What an actor needs to render `task` (the scene comes as a ref beside it)."""
    return {
        "item": task.item,
        "method": task.method,
        "size": args.size,
        "filter": args.filter,
        "background": args.background,
        "samples": args.samples,
        "npy": task.npy is not None,
        "frame": task.frame,
        "frames": task.frames,
    }


def _write_frame(task, png: bytes, npy: bytes | None) -> str | None:
    """The returned bytes under their final names (atomically); the reason when that failed."""
    try:
        write_atomic(task.png, lambda tmp: tmp.write_bytes(png))
        if task.npy is not None and npy is not None:
            write_atomic(task.npy, lambda tmp: tmp.write_bytes(npy))
    except (PolarbumpError, OSError) as err:
        return describe_error(err)
    return None


def _none_started(ray) -> PolarbumpError:
    return PolarbumpError(
        f"no Ray worker started in {READY_TIMEOUT:.0f} s "
        f"(the cluster has {ray.cluster_resources()}; each worker needs a GPU, or a CPU where there is none)"
    )


class RayEngine:
    """Renders planned batch tasks on Ray; `collect(Result)` is called once per task."""

    def __init__(self, address=None, workers=None, backend="auto", threads=None, log=None):
        self.address, self.workers, self.backend, self.threads = address, workers, backend, threads
        self.log = log or sys.stderr
        self.stats = Stats()
        self.actors: list = []

    def after_result(self) -> None:
        """Called after each collected frame (a seam for the fault tests)."""

    def run(self, tasks, arg_map: dict, collect) -> Stats:
        ray = import_ray()
        start = time.perf_counter()
        started_here = not ray.is_initialized()
        if started_here:
            check_reachable(self.address)
            try:
                ray.init(address=self.address, log_to_driver=False, logging_level="WARNING")
            except (ConnectionError, ValueError, RuntimeError) as err:
                raise InputError(
                    f"--address {self.address or '(local)'}", f"cannot start or reach Ray ({err})"
                ) from None
        try:
            self._run(ray, start, list(tasks), arg_map, collect)
        finally:
            for actor in self.actors:
                ray.kill(actor)
            if started_here:
                ray.shutdown()
        return self.stats

    def _start_actors(self, ray):
        gpus = int(ray.cluster_resources().get("GPU", 0))
        cpus = int(ray.cluster_resources().get("CPU", 1))
        n = self.workers or gpus or max(1, cpus)
        resources = {"num_gpus": 1, "num_cpus": 1} if gpus else {"num_cpus": 1}  # a CPU for the PNG encoding
        actor_class = ray.remote(max_restarts=RESTARTS, max_task_retries=0, **resources)(FrameWorker)
        self.actors = [actor_class.remote(self.backend, self.threads) for _ in range(n)]
        self.stats.started = n
        return {a.ready.remote(): i for i, a in enumerate(self.actors)}

    def _run(self, ray, start, tasks, arg_map, collect) -> None:
        from ray.exceptions import RayError

        stats, pending, inflight = self.stats, deque((t, 0) for t in tasks), {}
        probes = self._start_actors(ray)  # ready() calls: a worker takes frames once it answers
        live, load, start_errors = set(), Counter(), []
        failed_probes = Counter()  # actor -> ready() calls failed in a row since it last answered
        remaining = Counter(t.item for t in tasks)
        scenes = SceneCache(keep=None)  # item -> its ref in the object store, until its last frame

        def finish(task, error):
            remaining[task.item] -= 1
            if remaining[task.item] == 0:
                scenes.drop(task.item)  # drops the driver's ref: Ray frees the scene
            collect(Result(task, error))
            self.after_result()

        def dispatch(i):
            while load[i] < DEPTH and pending:
                task, attempt = pending.popleft()
                args = arg_map[task.item]
                try:  # the driver builds each scene once (its warnings are said here, once)
                    ref = scenes.get(task.item, lambda a=args: ray.put(scene_from_args(a)))
                except Exception as err:
                    finish(task, describe_error(err))
                    continue
                inflight[self.actors[i].render.remote(_job(task, args), [ref])] = (i, task, attempt)
                load[i] += 1

        def probe(i):
            """Take worker i off the rota until it answers again (Ray restarts a dead one)."""
            live.discard(i)
            if i in probes.values():
                return
            if failed_probes[i] > RESTARTS:  # Ray has given up on it
                return
            probes[self.actors[i].ready.remote()] = i

        while pending or inflight:
            for i in sorted(live):
                dispatch(i)
            if not live and not probes and not inflight:
                why = f"each died {RESTARTS + 1} times" if stats.workers else (start_errors or ["none could start"])[0]
                while pending:
                    finish(pending.popleft()[0], f"no Ray worker is running ({why})")
                break
            done, _ = ray.wait(list(inflight) + list(probes), num_returns=1, timeout=None if live else READY_TIMEOUT)
            if not done:
                raise _none_started(ray)
            ref = done[0]
            if ref in probes:
                i = probes.pop(ref)
                try:
                    pid, gl = ray.get(ref)
                    live.add(i)
                    failed_probes[i] = 0
                    stats.answered(i, pid, gl, len(live), start)
                except RayError as err:
                    failed_probes[i] += 1
                    if i not in stats.pids:
                        start_errors.append(describe_error(err.__cause__ or err).splitlines()[0])
                    probe(i)
                continue
            i, task, attempt = inflight.pop(ref)
            load[i] -= 1
            try:
                png, npy, error = ray.get(ref)
            except RayError as err:  # the worker died (killed, out of memory, ...) with the frame
                stats.deaths += i in live  # its first lost frame; it takes no more until it answers again
                probe(i)
                if attempt < RETRIES:
                    stats.retried += 1
                    pending.appendleft((task, attempt + 1))
                else:
                    finish(task, f"the Ray worker rendering it died {attempt + 1} times ({type(err).__name__})")
                continue
            finish(task, error if error is not None else _write_frame(task, png, npy))
        if stats.workers:
            print(stats.summary(), file=self.log)
