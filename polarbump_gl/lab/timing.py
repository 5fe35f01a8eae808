"""GPU frame times from GL timer queries (GL_TIME_ELAPSED), beside the wall clock.

A GPU draws one of our frames in tens of microseconds, less than Python takes to set a draw up,
so one sample is a loop of `reps` frames (clear + draw of the already bound variant) inside one
query, sized so that each sample holds at least TARGET_S of GPU time: a timer tick of even a few
microseconds is then under 0.1% of a sample. The wall clock runs around the same loop and
the finish after it. Variants are interleaved round-robin with a rotating start, as the wall-clock
bench does.

On a software renderer (llvmpipe) a timer query measures no shading (the fragment work runs on
the CPU threads outside it), so there the figures are not reported: the query path runs once and
the result says why it was rejected.
"""

from __future__ import annotations

import gc
import math
import statistics
import time
from collections.abc import Callable

import moderngl

from polarbump_gl.gl.egl_devices import is_software_renderer
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.gl.variant import material_runs, method_defines
from polarbump_gl.methods.record import Method
from polarbump_gl.metrics import ERROR_BASELINE
from polarbump_gl.scene.scene import Scene

TARGET_S = 0.005  # GPU time per sample
MAX_REPS = 2000  # a loop longer than this would mean a frame under 2.5 us: the target is met anyway
# a sample whose CPU submission took this share of its GPU time or more may hold GPU idle time
CPU_BOUND = 0.9


def software_reason(ctx: moderngl.Context) -> str | None:
    """Why timer queries are not reported on this GL, or None on a hardware renderer."""
    renderer = ctx.info.get("GL_RENDERER", "")
    if is_software_renderer(renderer):
        return f"GL_RENDERER {renderer!r} is a software renderer: its timer queries do not measure the shading"
    return None


class Variant:
    """One method's frame, set up once per sample and then replayed without Python's draw setup."""

    def __init__(self, renderer: Renderer, scene: Scene, method: Method, size, filter: str):
        self.renderer, self.scene, self.method, self.size, self.filter = renderer, scene, method, size, filter
        runs = material_runs(scene)
        # several materials need their uniforms set between runs: then every frame is a full draw
        self.replay = len(runs) == 1
        self._count = runs[0][2]
        self._fbo = self._vao = None

    def setup(self) -> None:
        """A full draw: binds this variant's program, textures and target (another variant's
        draw may have rebound the texture units since)."""
        self._fbo = self.renderer.draw(self.scene, self.method, self.size, self.filter)
        if self.replay and self._vao is None:
            prog = self.renderer.program(method_defines(self.method, self.scene.material, scene=self.scene))
            self._vao = self.renderer.vertex_array(self.scene, self.method, prog)

    def frame(self) -> None:
        if not self.replay:
            self.renderer.draw(self.scene, self.method, self.size, self.filter)
            return
        self._fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self._vao.render(moderngl.TRIANGLES, vertices=3 * self._count, first=0)


def sample(variant: Variant, reps: int, query=None) -> dict:
    """Seconds per frame of one loop of `reps` frames: wall, CPU submission, and GPU (query)."""
    ctx = variant.renderer.ctx
    variant.setup()
    ctx.finish()
    start = time.perf_counter()
    if query is not None:
        with query:
            for _ in range(reps):
                variant.frame()
    else:
        for _ in range(reps):
            variant.frame()
    submit = time.perf_counter() - start
    ctx.finish()
    wall = time.perf_counter() - start
    out = {"wall": wall / reps, "submit": submit / reps}
    if query is not None:
        out["gpu"] = query.elapsed * 1e-9 / reps  # GL_TIME_ELAPSED is in nanoseconds
    return out


def calibrate(variants: list[Variant], query=None, target_s: float = TARGET_S) -> int:
    """Frames per sample so that the fastest variant's sample holds target_s."""
    fastest = math.inf
    for v in variants:
        s = sample(v, 2, query)
        fastest = min(fastest, s.get("gpu", s["wall"]))
    if fastest <= 0 or not math.isfinite(fastest):
        return MAX_REPS
    return max(1, min(MAX_REPS, math.ceil(target_s / fastest)))


def round_robin(runs: dict[str, Callable[[], object]], rounds: int, after_round=None) -> dict[str, list]:
    """{name: what runs[name]() returned in each round}: every run once a round, the first one
    rotating so none always follows the same one, the garbage collector off while timing.
    after_round(r), if given, is called after round r (from 0)."""
    got: dict[str, list] = {name: [] for name in runs}
    names = list(runs)
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        for r in range(rounds):
            k = r % len(names)
            for name in names[k:] + names[:k]:
                got[name].append(runs[name]())
            if after_round:
                after_round(r)
    finally:
        if was_enabled:
            gc.enable()
    return got


def time_variants(
    renderer: Renderer,
    scene: Scene,
    methods: list[Method],
    size,
    frames: int,
    warmup: int = 1,
    filter: str = "trilinear",
    allow_software: bool = False,
    target_s: float = TARGET_S,
    progress=None,
) -> dict:
    """{'reps', 'samples': {name: {'wall': [...], 'submit': [...], 'gpu': [...]}}}, seconds per frame.
    Raises RuntimeError on a software renderer unless allow_software (the tests run the path there)."""
    reason = software_reason(renderer.ctx)
    if reason and not allow_software:
        raise RuntimeError(reason)
    query = renderer.ctx.query(time=True)
    variants = [Variant(renderer, scene, m, size, filter) for m in methods]
    for _ in range(warmup):  # compiles, uploads, and first-use costs out of the way
        for v in variants:
            sample(v, 1, query)
    reps = calibrate(variants, query, target_s)
    runs = {v.method.name: (lambda v=v: sample(v, reps, query)) for v in variants}
    label = f"{scene.name} {size[0]}x{size[1]}: GPU timing round"
    rounds = round_robin(runs, frames, progress and (lambda r: progress(f"{label} {r + 1}/{frames}")))
    samples = {name: {key: [s[key] for s in got] for key in ("wall", "submit", "gpu")} for name, got in rounds.items()}
    return {"reps": reps, "samples": samples}


def stats(samples: dict, reference: dict, covered: int) -> dict:
    """Medians in ms per frame, the paired ratio against `reference`'s samples of the same rounds."""
    gpu, wall, submit = samples["gpu"], samples["wall"], samples["submit"]
    med = statistics.median(gpu)
    paired = [a / b for a, b in zip(gpu, reference["gpu"]) if b > 0]
    return {
        "gpu_median_ms": med * 1e3,
        "gpu_min_ms": min(gpu) * 1e3,
        "gpu_max_ms": max(gpu) * 1e3,
        "wall_median_ms": statistics.median(wall) * 1e3,
        "submit_median_ms": statistics.median(submit) * 1e3,
        "frames": len(gpu),
        "mpix_s": covered / med / 1e6 if med > 0 else None,
        "ratio_tbn": med / statistics.median(reference["gpu"]) if statistics.median(reference["gpu"]) > 0 else None,
        "paired_ratio_tbn": statistics.median(paired) if paired else None,
        "rounds_faster_than_tbn": sum(x < 1.0 for x in paired),
        # the GPU may have waited for Python's commands: the query then includes that idle time
        "cpu_bound": statistics.median(submit) >= CPU_BOUND * med,
    }


def bench_gpu(
    renderer: Renderer,
    scenes: list[Scene],
    methods: list[Method],
    sizes,
    frames: int,
    warmup: int,
    filter: str = "trilinear",
    deadline: float | None = None,
    allow_software: bool = False,
    progress=None,
) -> dict:
    """Timer-query frame times per size and scene, or {'unavailable': why} on a software renderer.
    `deadline` (time.monotonic()) skips the sizes and scenes not started by then."""
    out = {
        "timer": "GL_TIME_ELAPSED",
        "target_ms": TARGET_S * 1e3,
        "sizes": [list(s) for s in sizes],
        "frames": frames,
        "warmup": warmup,
        "filter": filter,
        "unavailable": None,
        "skipped": [],
        "runs": {},
    }
    reason = software_reason(renderer.ctx)
    if reason and not allow_software:
        # the path runs once, so a GL without timer queries fails here and not first on a GPU
        v = Variant(renderer, scenes[0], methods[0], tuple(sizes[0]), filter)
        sample(v, 1, renderer.ctx.query(time=True))
        out["unavailable"] = reason
        return out
    for size in sizes:
        size = (int(size[0]), int(size[1]))
        key = f"{size[0]}x{size[1]}"
        out["runs"][key] = {}
        for scene in scenes:
            if deadline is not None and time.monotonic() > deadline:
                out["skipped"].append(f"{scene.name} {key}")
                continue
            covered = int(renderer.render(scene, ERROR_BASELINE, size, filter).mask.sum())
            t = time_variants(renderer, scene, methods, size, frames, warmup, filter, allow_software, progress=progress)
            ref = t["samples"].get(ERROR_BASELINE) or next(iter(t["samples"].values()))
            out["runs"][key][scene.name] = {
                "reps": t["reps"],
                "covered_pixels": covered,
                "results": {name: stats(s, ref, covered) for name, s in t["samples"].items()},
            }
    return out
