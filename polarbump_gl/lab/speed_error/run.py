"""Speed against error, measured: errors against the float64 reference, interleaved frame times,
op counts and per-op costs, per scene and method. Formatting is in tables.py and report.py, the
command line in cli.py."""

from __future__ import annotations

import os
import platform
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from polarbump_gl.builtin.scenes import BUILTIN, builtin_scene
from polarbump_gl.errors import InputError
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.gl import egl_devices
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.gl.variant import bytes_per_vertex, method_defines
from polarbump_gl.lab import timing
from polarbump_gl.lab.speed_error import nir, opcost, peers
from polarbump_gl.lab.speed_error.analysis import LEVEL, analyse
from polarbump_gl.lab.speed_error.peers import PyrenderPeer
from polarbump_gl.methods.record import Method
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.metrics import measure_methods
from polarbump_gl.progress import Progress
from polarbump_gl.scene.scene import Scene

FULL_SCENES = ("default", "sphere-pole", "torus", "dense")
QUICK_SCENES = ("default", "sphere-pole")
# The paper's per-vector claim (docs/method.md): eq. 5 vs eq. 1, for L and H together.
PAPER = {
    "polar": {"fmul": 12, "fadd": 6, "lookups": 12, "normalize": 0},
    "tbn": {"fmul": 18, "fadd": 12, "lookups": 0, "normalize": 2},
}


@dataclass
class Config:
    size: tuple[int, int] = (1920, 1080)
    frames: int = 15
    warmup: int = 3
    scenes: tuple[str, ...] = FULL_SCENES
    methods: tuple[str, ...] = ()  # () = every method in METHODS
    filter: str = "trilinear"
    peer: bool = True
    ops: bool = True
    opcost: bool = True
    opcost_size: tuple[int, int] = (1920, 1080)
    opcost_rounds: int = 9
    gpu_sizes: tuple[tuple[int, int], ...] = ((1920, 1080), (3840, 2160))  # timer queries; not on llvmpipe
    quick: bool = False
    extra: dict = field(default_factory=dict)


def quick_config() -> Config:
    return Config(
        size=(320, 240),
        frames=5,
        warmup=1,
        scenes=QUICK_SCENES,
        peer=False,
        opcost_size=(320, 240),
        opcost_rounds=3,
        gpu_sizes=((320, 240),),
        quick=True,
    )


# -- scenes ------------------------------------------------------------------------------
def bench_scene(name: str) -> Scene:
    if name not in BUILTIN:
        raise InputError("--scenes", f"unknown scene {name!r}; choose from {', '.join(BUILTIN)}")
    return builtin_scene(name)


# -- errors ------------------------------------------------------------------------------
def bench_errors(st: dict) -> dict:
    """The bench's error figures, from metrics.error_stats (measured with tolerance one level):
    levels (linear x 255, as compare.py; worst channel) and L'' angles."""
    a = st.get("all")
    if a is None:  # nothing covered
        return {"max": 0.0, "p99": 0.0, "mean": 0.0, "over1_pct": 0.0, "angle_max": 0.0, "angle_p99": 0.0}
    return {
        "max": a["max_levels"],
        "p99": a["p99_levels"],
        "mean": a["mean_levels"],
        "over1_pct": a["over_tolerance"] / st["covered_pixels"] * 100.0,
        "angle_max": st["light_t_max_angle_deg"],
        "angle_p99": st["light_t_p99_angle_deg"],
    }


def measure_errors(renderer: Renderer, scene: Scene, methods: list[Method], size, progress=None) -> tuple[dict, int]:
    """({method: {'impl': stats | None, 'method': stats, 'verified': bool, 'note': str}}, covered pixels)."""
    out, covered = {}, 0
    for p in measure_methods(renderer, scene, methods, size, tolerance=LEVEL / 255, mirror_required=False):
        entry = {
            "method": bench_errors(p.error),
            "impl": bench_errors(p.implementation) if p.implementation is not None else None,
            "note": p.note,
        }
        entry["verified"] = entry["impl"] is not None and entry["impl"]["p99"] < LEVEL
        out[p.method.name] = entry
        covered = p.error["covered_pixels"]
        if progress:
            progress(f"{scene.name}: errors of {p.method.name}")
    return out, covered


# -- timing ------------------------------------------------------------------------------
def time_frames(
    renderer: Renderer,
    scene: Scene,
    methods: list[Method],
    size,
    frames: int,
    warmup: int,
    filter: str = "trilinear",
    peer=None,
    progress=None,
) -> dict:
    """{name: [seconds per frame]}: round-robin, a rotating start, gc off while timing."""
    ctx = renderer.ctx
    runs = {m.name: (lambda m=m: _our_frame(renderer, scene, m, size, filter)) for m in methods}
    if peer is not None:
        runs["pyrender"] = peer.frame
    names = list(runs)
    for _ in range(warmup):
        for name in names:
            runs[name]()
    ctx.finish()
    after_round = progress and (lambda r: progress(f"{scene.name}: timing round {r + 1}/{frames}"))
    return timing.round_robin(runs, frames, after_round)


def _our_frame(renderer: Renderer, scene: Scene, method: Method, size, filter: str) -> float:
    start = time.perf_counter()
    renderer.draw(scene, method, size, filter)
    renderer.ctx.finish()
    return time.perf_counter() - start


def timing_stats(seconds: list[float], covered: int) -> dict:
    med = statistics.median(seconds)
    return {
        "median_ms": med * 1e3,
        "min_ms": min(seconds) * 1e3,
        "max_ms": max(seconds) * 1e3,
        "frames": len(seconds),
        "mpix_s": covered / med / 1e6,
    }


# -- the machine -------------------------------------------------------------------------
def machine_info(renderer: Renderer) -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    info = renderer.ctx.info
    cores = os.cpu_count() or 1
    lp = os.environ.get("LP_NUM_THREADS")
    import moderngl

    return {
        "cpu": cpu,
        "cores": cores,
        "lp_num_threads": int(lp) if lp and lp.isdigit() else None,
        "threads": int(lp) if lp and lp.isdigit() else cores,
        "gl_renderer": info.get("GL_RENDERER", "?"),
        "gl_version": info.get("GL_VERSION", "?"),
        **egl_devices.identity(renderer.ctx),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "moderngl": moderngl.__version__,
        "platform": platform.platform(),
    }


# -- the run -----------------------------------------------------------------------------
def _method_records(cfg: Config, methods: list[Method], material, bar) -> dict:
    """Per method: its summary, defines, bytes per vertex and (with cfg.ops) Mesa's op counts."""
    ops = {}
    if cfg.ops:
        bar.update(1, "op counts from Mesa's NIR")
        ops = nir.dump([method_defines(m, material) for m in methods])
    return {
        m.name: {
            "summary": m.summary,
            "defines": list(method_defines(m, material)),
            "bytes_per_vertex": bytes_per_vertex(m),
            "ops": ops.get(method_defines(m, material)) if cfg.ops else None,
        }
        for m in methods
    }


def _paired_timing(samples: dict, name: str, covered: int) -> dict:
    """timing_stats of `name`, and its ratio to tbn round by round (same round: same load)."""
    t = timing_stats(samples[name], covered)
    paired = [a / b for a, b in zip(samples[name], samples["tbn"])]
    t["paired_ratio_tbn"] = statistics.median(paired)
    t["rounds_faster_than_tbn"] = sum(x < 1.0 for x in paired)
    return t


def _peer_timing(peer, seconds: list[float], covered: int) -> dict:
    return {
        "name": "pyrender",
        "renderer": peer.renderer,
        **timing_stats(seconds, covered),
        "render_call_ms": statistics.median(peer.render_seconds() for _ in range(3)) * 1e3,
    }


def run_bench(cfg: Config, renderer: Renderer | None = None, stream=None) -> dict:  # None: stderr when called
    started = time.perf_counter()
    renderer = renderer if renderer is not None else Renderer()
    methods = [METHODS[n] for n in cfg.methods] if cfg.methods else list(METHODS.values())
    if "tbn" not in {m.name for m in methods}:
        methods.insert(0, METHODS["tbn"])  # the method error's reference, and the ratio's
    scenes = [bench_scene(n) for n in cfg.scenes]
    peer_reason = None
    if cfg.peer:
        peer_reason = peers.unavailable()
    steps = len(scenes) * (len(methods) + cfg.frames + 1) + 2
    bar = Progress(steps, stream=stream)
    result = {
        "meta": {
            "machine": machine_info(renderer),
            "config": _config_json(cfg),
            "peer": None,
            "peer_unavailable": peer_reason if cfg.peer else "not requested (--no-peer or --quick)",
        },
        "methods": {},
        "scenes": {},
        "opcost": None,
    }
    result["methods"] = _method_records(cfg, methods, scenes[0].material, bar)
    for scene in scenes:
        tri = len(scene.mesh.indices)
        entry = {"triangles": tri, "vertices": len(scene.mesh.positions), "results": {}, "peer": None}
        errs, covered = measure_errors(renderer, scene, methods, cfg.size, lambda label: bar.update(1, label))
        entry["covered_pixels"] = covered
        peer = None
        if cfg.peer and peer_reason is None:
            bar.update(1, f"{scene.name}: starting pyrender")
            try:
                peer = PyrenderPeer(scene, cfg.size)
            except (RuntimeError, OSError) as err:
                peer_reason = f"pyrender failed to start: {err}"
                result["meta"]["peer_unavailable"] = peer_reason
        else:
            bar.update(1, f"{scene.name}: timing")
        try:
            samples = time_frames(
                renderer,
                scene,
                methods,
                cfg.size,
                cfg.frames,
                cfg.warmup,
                cfg.filter,
                peer,
                lambda label: bar.update(1, label),
            )
            if peer is not None:
                entry["peer"] = _peer_timing(peer, samples.pop("pyrender"), covered)
                result["meta"]["peer"] = "pyrender " + _version("pyrender") + ", PyOpenGL " + _version("OpenGL")
                if scene.name == scenes[0].name:  # the side-by-side picture of the report
                    ours = renderer.render(scene, "tbn", cfg.size, cfg.filter)
                    entry["peer_image"] = np.concatenate([to_srgb8(ours.color, ours.mask, (0, 0, 0)), peer.image()], 1)
        finally:
            if peer is not None:
                peer.close()
        entry["results"] = {m.name: {"time": _paired_timing(samples, m.name, covered), **errs[m.name]} for m in methods}
        _ratios(entry["results"])
        result["scenes"][scene.name] = entry
    if cfg.gpu_sizes:  # GL timer queries; on llvmpipe only the reason they are not reported
        result["gpu"] = timing.bench_gpu(
            renderer, scenes, methods, cfg.gpu_sizes, cfg.frames, cfg.warmup, cfg.filter, cfg.extra.get("deadline")
        )
    if cfg.opcost:
        bar.update(1, "per-op costs (full-screen probes)")
        result["opcost"] = opcost.measure(renderer.ctx, cfg.opcost_size, cfg.opcost_rounds)
        result["opcost_latency"] = opcost.measure(renderer.ctx, cfg.opcost_size, cfg.opcost_rounds, chain=True)
    bar.update(1, "analysis")
    bar.close()
    result["analysis"] = analyse(result)
    result["meta"]["wall_s"] = time.perf_counter() - started
    return result


def _version(module: str) -> str:
    try:
        return str(__import__(module).__version__)
    except Exception:  # pragma: no cover - only for the label
        return "?"


def _config_json(cfg: Config) -> dict:
    return {
        "size": list(cfg.size),
        "frames": cfg.frames,
        "warmup": cfg.warmup,
        "scenes": list(cfg.scenes),
        "filter": cfg.filter,
        "quick": cfg.quick,
        "error_filter": "bilinear",
        "gpu_sizes": [list(s) for s in cfg.gpu_sizes],
    }


def _ratios(results: dict) -> None:
    tbn = results["tbn"]["time"]["median_ms"]
    fetch = results["fetch"]["time"]["median_ms"] if "fetch" in results else None
    for r in results.values():
        t = r["time"]
        t["ratio_tbn"] = t["median_ms"] / tbn
        t["ratio_fetch"] = t["median_ms"] / fetch if fetch else None


def check_finite(obj, path="result") -> list[str]:
    """Paths of every number in the JSON that is not finite (the test wants none)."""
    bad = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            bad += check_finite(v, f"{path}.{k}")
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            bad += check_finite(v, f"{path}[{i}]")
    elif isinstance(obj, float) and not np.isfinite(obj):
        bad.append(path)
    return bad


# -- outputs -----------------------------------------------------------------------------
def to_json(result: dict) -> dict:
    """The result without its pictures."""
    return {
        k: (
            {sk: {kk: vv for kk, vv in sv.items() if kk != "peer_image"} for sk, sv in v.items()}
            if k == "scenes"
            else v
        )
        for k, v in result.items()
    }
