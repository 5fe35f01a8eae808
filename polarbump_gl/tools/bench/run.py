"""Speed against error, measured: errors against the float64 reference, interleaved frame times,
op counts and per-op costs, per scene and method. Formatting is in tables.py and report.py, the
command line in cli.py."""

from __future__ import annotations

import gc
import os
import platform
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from polarbump_gl.builtin import primitives as assets
from polarbump_gl.builtin.scenes import BUILTIN, builtin_scene, bump_map
from polarbump_gl.errors import InputError
from polarbump_gl.formats.image import to_srgb8
from polarbump_gl.gl.renderer import Renderer, bytes_per_vertex, method_defines
from polarbump_gl.methods.registry import METHODS, Method
from polarbump_gl.metrics import angular_error_deg, displayable
from polarbump_gl.progress import Progress
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.scene import Scene
from polarbump_gl.tools.bench import nir, opcost, peers
from polarbump_gl.tools.bench.peers import PyrenderPeer

FULL_SCENES = ("default", "sphere-pole", "torus", "dense")
QUICK_SCENES = ("default", "sphere-pole")
LEVEL = 1.0  # one 8-bit level, 1/255: the bar for "within the reference"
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
        quick=True,
    )


# -- scenes ------------------------------------------------------------------------------
def bench_scene(name: str) -> Scene:

    if name == "dense":
        return Scene(
            assets.dense_sphere(),
            Material(normal_map=bump_map()),
            Light(np.array([0.35, 0.45, 1.0])),
            Camera(np.array([0.0, 0.0, 4.2]), np.zeros(3), (0.0, 1.0, 0.0), 36.0),
            "dense",
        )
    if name not in BUILTIN:
        raise InputError("--scenes", f"unknown scene {name!r}; choose from {', '.join((*BUILTIN, 'dense'))}")
    return builtin_scene(name)


# -- errors ------------------------------------------------------------------------------
def error_stats(color, light_t, ref_color, ref_light_t) -> dict:
    """Per-pixel rows: levels (linear x 255, as compare.py; worst channel) and L'' angles."""
    levels = np.abs(displayable(color) - displayable(ref_color)).max(axis=-1) * 255.0
    angle = angular_error_deg(light_t, ref_light_t)
    if levels.size == 0:
        return {"max": 0.0, "p99": 0.0, "mean": 0.0, "over1_pct": 0.0, "angle_max": 0.0, "angle_p99": 0.0}
    return {
        "max": float(levels.max()),
        "p99": float(np.percentile(levels, 99)),
        "mean": float(levels.mean()),
        "over1_pct": float(np.mean(levels > LEVEL) * 100.0),
        "angle_max": float(angle.max()),
        "angle_p99": float(np.percentile(angle, 99)),
    }


def measure_errors(renderer: Renderer, scene: Scene, methods: list[Method], size, progress=None) -> tuple[dict, int]:
    """({method: {'impl': stats | None, 'method': stats, 'verified': bool, 'note': str}}, covered pixels)."""
    shade = getattr(reference, "shade", reference.fragment)
    names = tuple(dict.fromkeys(a for m in methods + [METHODS["tbn"]] for a in m.attributes))
    surface = reference.visible_surface(renderer, scene, size, names)
    ref_tbn = shade(METHODS["tbn"], scene, surface)
    out = {}
    for m in methods:
        frame = renderer.render(scene, m, size, "bilinear", write_light_t=True)
        if not np.array_equal(frame.mask, surface.mask):
            raise RuntimeError(f"{m.name}: GL coverage differs from the visibility buffer on {scene.name}")
        color, light_t = frame.color[surface.mask], frame.light_t[surface.mask]
        entry = {"method": error_stats(color, light_t, *ref_tbn), "impl": None, "note": ""}
        try:
            entry["impl"] = error_stats(color, light_t, *shade(m, scene, surface))
        except ValueError as err:  # no NumPy mirror for this method
            entry["note"] = str(err)
        entry["verified"] = entry["impl"] is not None and entry["impl"]["p99"] < LEVEL
        out[m.name] = entry
        if progress:
            progress(f"{scene.name}: errors of {m.name}")
    return out, int(surface.mask.sum())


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
    samples = {name: [] for name in names}
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        for r in range(frames):
            k = r % len(names)
            for name in names[k:] + names[:k]:
                samples[name].append(runs[name]())
            if progress:
                progress(f"{scene.name}: timing round {r + 1}/{frames}")
    finally:
        if was_enabled:
            gc.enable()
    return samples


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
        "python": platform.python_version(),
        "numpy": np.__version__,
        "moderngl": moderngl.__version__,
        "platform": platform.platform(),
    }


# -- the run -----------------------------------------------------------------------------
def run_bench(cfg: Config, renderer: Renderer | None = None, stream=sys.stderr) -> dict:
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
    material = scenes[0].material
    ops = {}
    if cfg.ops:
        bar.update(1, "op counts from Mesa's NIR")
        ops = nir.dump([method_defines(m, material) for m in methods])
    for m in methods:
        counts = ops.get(method_defines(m, material)) if cfg.ops else None
        result["methods"][m.name] = {
            "summary": m.summary,
            "defines": list(method_defines(m, material)),
            "bytes_per_vertex": bytes_per_vertex(m),
            "ops": counts,
        }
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
                entry["peer"] = {
                    "name": "pyrender",
                    "renderer": peer.renderer,
                    **timing_stats(samples.pop("pyrender"), covered),
                    "render_call_ms": statistics.median(peer.render_seconds() for _ in range(3)) * 1e3,
                }
                result["meta"]["peer"] = "pyrender " + _version("pyrender") + ", PyOpenGL " + _version("OpenGL")
                if scene.name == scenes[0].name:  # the side-by-side picture of the report
                    ours = renderer.render(scene, "tbn", cfg.size, cfg.filter)
                    entry["peer_image"] = np.concatenate([to_srgb8(ours.color, ours.mask, (0, 0, 0)), peer.image()], 1)
        finally:
            if peer is not None:
                peer.close()
        for m in methods:
            t = timing_stats(samples[m.name], covered)
            paired = [a / b for a, b in zip(samples[m.name], samples["tbn"])]  # same round: same load
            t["paired_ratio_tbn"] = statistics.median(paired)
            t["rounds_faster_than_tbn"] = sum(x < 1.0 for x in paired)
            entry["results"][m.name] = {"time": t, **errs[m.name]}
        _ratios(entry["results"])
        result["scenes"][scene.name] = entry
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
    }


def _ratios(results: dict) -> None:
    tbn = results["tbn"]["time"]["median_ms"]
    fetch = results["fetch"]["time"]["median_ms"] if "fetch" in results else None
    for r in results.values():
        t = r["time"]
        t["ratio_tbn"] = t["median_ms"] / tbn
        t["ratio_fetch"] = t["median_ms"] / fetch if fetch else None


# -- analysis ----------------------------------------------------------------------------
def pareto(points: dict[str, tuple[float, float]]) -> list[str]:
    """Names not dominated in (time, error): nothing else is both faster and more accurate."""
    order = sorted(points, key=lambda n: (points[n][0], points[n][1]))
    front, best = [], float("inf")
    for n in order:
        if points[n][1] < best:
            front.append(n)
            best = points[n][1]
    return front


def analyse(result: dict) -> dict:
    """The figures the report's conclusions quote, computed, not typed."""
    out = {"pareto": {}, "faster_polar_within_level": {}, "peer_ratio": {}, "slowest": None, "model": {}}
    for sname, s in result["scenes"].items():
        res = s["results"]
        out["pareto"][sname] = pareto({n: (r["time"]["median_ms"], r["method"]["p99"]) for n, r in res.items()})
        tbn_ms = res["tbn"]["time"]["median_ms"]
        out["faster_polar_within_level"][sname] = [  # faster by the median and by the paired ratio
            n
            for n, r in res.items()
            if n.startswith("polar")
            and r["time"]["median_ms"] < tbn_ms
            and r["time"].get("paired_ratio_tbn", 0.0) < 1.0
            and r["method"]["p99"] < LEVEL
        ]
        if s.get("peer"):
            out["peer_ratio"][sname] = {"tbn": tbn_ms / s["peer"]["median_ms"]}
            polar = [n for n in res if n.startswith("polar")]
            if polar:
                best = min(polar, key=lambda n: res[n]["time"]["median_ms"])
                out["peer_ratio"][sname]["best_polar"] = best
                out["peer_ratio"][sname]["best_polar_ratio"] = res[best]["time"]["median_ms"] / s["peer"]["median_ms"]
    totals = {}
    for s in result["scenes"].values():
        for n, r in s["results"].items():
            totals[n] = totals.get(n, 0.0) + r["time"]["ratio_tbn"]
    if totals:
        out["slowest"] = max(totals, key=totals.get)
    costs = result.get("opcost")
    fetch_ops = (result["methods"].get("fetch") or {}).get("ops")
    if costs and fetch_ops:
        for n, meta in result["methods"].items():
            if not meta["ops"]:
                continue
            table = "nearest" if n.endswith("-nearest") else "linear"
            parts = opcost.model(meta["ops"]["fragment"], costs, table)
            base = opcost.model(fetch_ops["fragment"], costs)
            lat = result.get("opcost_latency")
            lat_parts = opcost.model(meta["ops"]["fragment"], lat, table) if lat else None
            lat_base = opcost.model(fetch_ops["fragment"], lat) if lat else None
            measured = {}
            for sname, s in result["scenes"].items():
                r, f = s["results"].get(n), s["results"].get("fetch")
                if r and f and s["covered_pixels"]:
                    measured[sname] = (r["time"]["median_ms"] - f["time"]["median_ms"]) * 1e6 / s["covered_pixels"]
            out["model"][n] = {
                "parts_ns_px": parts,
                "total_ns_px": sum(parts.values()),
                "vs_fetch_ns_px": sum(parts.values()) - sum(base.values()),
                "latency_parts_ns_px": lat_parts,
                "latency_vs_fetch_ns_px": (sum(lat_parts.values()) - sum(lat_base.values()) if lat_parts else None),
                "measured_vs_fetch_ns_px": measured,
            }
    return out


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
