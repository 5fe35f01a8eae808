"""Speed against error: every method variant, timed and checked against the float64 reference.

    python -m polarbump_gl.tools.bench.run              # full run: 1920x1080, four scenes, into out/bench/
    python -m polarbump_gl.tools.bench.run --quick      # 320x240, two scenes, in well under a minute
    python -m polarbump_gl.tools.bench.run --docs       # full run, and docs/benchmark.md + docs/img/bench_*
    python render.py bench ...                # the same

Per scene and variant (every method in methods.METHODS, so new ones are measured too):
- errors against the float64 reference, first: implementation (GL X vs reference X) and
  method (GL X vs reference tbn): max, p99 and mean in 8-bit levels (linear x 255), and the max angle
  of L'' in degrees. A variant whose implementation p99 is over 1 level is flagged;
- frame time: median over --frames frames after warm-up, wall clock around draw + finish,
  the variants interleaved round-robin (and pyrender's frame with them when installed);
- op counts from Mesa's NIR (nir.py), bytes per vertex, and per-op costs (opcost.py), from
  which the slowest variant's cost is broken down.
Writes bench.json, bench.csv, bench.md and (with matplotlib, the `plot` extra) bench.png.
"""
from __future__ import annotations

import argparse
import csv
import gc
import json
import os
import platform
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from polarbump_gl.builtin import primitives as assets

from polarbump_gl.tools.bench import nir

from polarbump_gl.tools.bench import opcost

from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.camera import Camera
from polarbump_gl.tools.compare import angular_error_deg, displayable
from polarbump_gl.errors import InputError
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.methods.registry import METHODS, Method, parse_methods
from polarbump_gl.progress import Progress
from polarbump_gl.gl.renderer import Renderer, bytes_per_vertex, method_defines
from polarbump_gl.scene.scene import Scene

FULL_SCENES = ("default", "sphere-pole", "torus", "dense")
QUICK_SCENES = ("default", "sphere-pole")
LEVEL = 1.0  # one 8-bit level, 1/255: the bar for "within the reference"
# The paper's per-vector claim (METHOD.md): eq. 5 vs eq. 1, for L and H together.
PAPER = {"polar": {"fmul": 12, "fadd": 6, "lookups": 12, "normalize": 0},
         "tbn": {"fmul": 18, "fadd": 12, "lookups": 0, "normalize": 2}}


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
    return Config(size=(320, 240), frames=5, warmup=1, scenes=QUICK_SCENES, peer=False,
                  opcost_size=(320, 240), opcost_rounds=3, quick=True)


# -- scenes ------------------------------------------------------------------------------
def bench_scene(name: str) -> Scene:
    from polarbump_gl.builtin.scenes import BUILTIN, builtin_scene, bump_map

    if name == "dense":
        return Scene(assets.dense_sphere(), Material(normal_map=bump_map()), Light(np.array([0.35, 0.45, 1.0])),
                     Camera(np.array([0.0, 0.0, 4.2]), np.zeros(3), (0.0, 1.0, 0.0), 36.0), "dense")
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
    return {"max": float(levels.max()), "p99": float(np.percentile(levels, 99)), "mean": float(levels.mean()),
            "over1_pct": float(np.mean(levels > LEVEL) * 100.0),
            "angle_max": float(angle.max()), "angle_p99": float(np.percentile(angle, 99))}


def measure_errors(renderer: Renderer, scene: Scene, methods: list[Method], size, progress=None
                   ) -> tuple[dict, int]:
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
def time_frames(renderer: Renderer, scene: Scene, methods: list[Method], size, frames: int, warmup: int,
                filter: str = "trilinear", peer=None, progress=None) -> dict:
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
    return {"median_ms": med * 1e3, "min_ms": min(seconds) * 1e3, "max_ms": max(seconds) * 1e3,
            "frames": len(seconds), "mpix_s": covered / med / 1e6}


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

    return {"cpu": cpu, "cores": cores, "lp_num_threads": int(lp) if lp and lp.isdigit() else None,
            "threads": int(lp) if lp and lp.isdigit() else cores,
            "gl_renderer": info.get("GL_RENDERER", "?"), "gl_version": info.get("GL_VERSION", "?"),
            "python": platform.python_version(), "numpy": np.__version__, "moderngl": moderngl.__version__,
            "platform": platform.platform()}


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
        from polarbump_gl.tools.bench import peers

        peer_reason = peers.unavailable()
    steps = len(scenes) * (len(methods) + cfg.frames + 1) + 2
    bar = Progress(steps, stream=stream)
    result = {"meta": {"machine": machine_info(renderer), "config": _config_json(cfg), "peer": None,
                       "peer_unavailable": peer_reason if cfg.peer else "not requested (--no-peer or --quick)"},
              "methods": {}, "scenes": {}, "opcost": None}
    material = scenes[0].material
    ops = {}
    if cfg.ops:
        bar.update(1, "op counts from Mesa's NIR")
        ops = nir.dump([method_defines(m, material) for m in methods])
    for m in methods:
        counts = ops.get(method_defines(m, material)) if cfg.ops else None
        result["methods"][m.name] = {"summary": m.summary, "defines": list(method_defines(m, material)),
                                     "bytes_per_vertex": bytes_per_vertex(m), "ops": counts}
    for scene in scenes:
        tri = len(scene.mesh.indices)
        entry = {"triangles": tri, "vertices": len(scene.mesh.positions), "results": {}, "peer": None}
        errs, covered = measure_errors(renderer, scene, methods, cfg.size, lambda label: bar.update(1, label))
        entry["covered_pixels"] = covered
        peer = None
        if cfg.peer and peer_reason is None:
            from polarbump_gl.tools.bench.peers import PyrenderPeer

            bar.update(1, f"{scene.name}: starting pyrender")
            try:
                peer = PyrenderPeer(scene, cfg.size)
            except (RuntimeError, OSError) as err:
                peer_reason = f"pyrender failed to start: {err}"
                result["meta"]["peer_unavailable"] = peer_reason
        else:
            bar.update(1, f"{scene.name}: timing")
        try:
            samples = time_frames(renderer, scene, methods, cfg.size, cfg.frames, cfg.warmup, cfg.filter, peer,
                                  lambda label: bar.update(1, label))
            if peer is not None:
                entry["peer"] = {"name": "pyrender", "renderer": peer.renderer,
                                 **timing_stats(samples.pop("pyrender"), covered),
                                 "render_call_ms": statistics.median(peer.render_seconds() for _ in range(3)) * 1e3}
                result["meta"]["peer"] = "pyrender " + _version("pyrender") + ", PyOpenGL " + _version("OpenGL")
                if scene.name == scenes[0].name:  # the side-by-side picture of the report
                    from polarbump_gl.formats.image import to_srgb8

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
    return {"size": list(cfg.size), "frames": cfg.frames, "warmup": cfg.warmup, "scenes": list(cfg.scenes),
            "filter": cfg.filter, "quick": cfg.quick, "error_filter": "bilinear"}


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
            n for n, r in res.items() if n.startswith("polar") and r["time"]["median_ms"] < tbn_ms
            and r["time"].get("paired_ratio_tbn", 0.0) < 1.0 and r["method"]["p99"] < LEVEL]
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
            out["model"][n] = {"parts_ns_px": parts, "total_ns_px": sum(parts.values()),
                               "vs_fetch_ns_px": sum(parts.values()) - sum(base.values()),
                               "latency_parts_ns_px": lat_parts,
                               "latency_vs_fetch_ns_px": (sum(lat_parts.values()) - sum(lat_base.values())
                                                          if lat_parts else None),
                               "measured_vs_fetch_ns_px": measured}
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
    return {k: ({sk: {kk: vv for kk, vv in sv.items() if kk != "peer_image"} for sk, sv in v.items()}
                if k == "scenes" else v) for k, v in result.items()}


CSV_FIELDS = ["scene", "method", "median_ms", "min_ms", "max_ms", "frames", "mpix_s", "ratio_tbn", "ratio_fetch",
              "impl_max", "impl_p99", "impl_mean", "impl_over1_pct", "impl_angle_max", "method_max", "method_p99",
              "method_mean", "method_over1_pct", "method_angle_max", "verified", "bytes_per_vertex", "alu", "fmul", "fadd", "ffma", "fsin_fcos",
              "frsq_fsqrt", "fdiv_frcp", "atan", "asin", "tex", "fddx_fddy", "vertex_alu"]


def csv_rows(result: dict) -> list[dict]:
    rows = []
    for sname, s in result["scenes"].items():
        for n, r in s["results"].items():
            meta = result["methods"][n]
            ops = (meta["ops"] or {}).get("fragment") or {}
            row = {"scene": sname, "method": n, **{k: r["time"][k] for k in
                   ("median_ms", "min_ms", "max_ms", "frames", "mpix_s", "ratio_tbn", "ratio_fetch")},
                   "verified": r["verified"], "bytes_per_vertex": meta["bytes_per_vertex"],
                   "vertex_alu": ((meta["ops"] or {}).get("vertex") or {}).get("alu")}
            for kind in ("impl", "method"):
                st = r[kind] or {}
                for k in ("max", "p99", "mean", "over1_pct", "angle_max"):
                    row[f"{kind}_{k}"] = st.get(k)
            row.update({k: ops.get(k) for k in nir.KINDS if k != "other"})
            rows.append(row)
        if s.get("peer"):
            p = s["peer"]
            rows.append({"scene": sname, "method": "pyrender (peer)", **{k: p.get(k) for k in
                         ("median_ms", "min_ms", "max_ms", "frames", "mpix_s")},
                         "ratio_tbn": p["median_ms"] / s["results"]["tbn"]["time"]["median_ms"]})
    return rows


def _f(x, digits=2) -> str:
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "**no**"
    if isinstance(x, (int, np.integer)):
        return str(x)
    return f"{x:.{digits}f}"


def _err(st) -> str:
    if st is None:
        return "no mirror"
    over = st.get("over1_pct")
    return f"{_f(st['max'])} / {_f(st['p99'])} / {_f(st['mean'], 3)}" + (f" / {_f(over, 3)}%" if over is not None else "")


def markdown_tables(result: dict) -> str:
    lines = []
    cfg = result["meta"]["config"]
    w, h = cfg["size"]
    for sname, s in result["scenes"].items():
        lines += [f"### Scene `{sname}`: {s['triangles']:,} triangles, {s['vertices']:,} vertices, "
                  f"{s['covered_pixels']:,} covered pixels of {w}x{h}", "",
                  "| variant | frame ms: median (min–max) | Mpix/s | × tbn | × fetch | impl. error, levels: "
                  "max / p99 / mean / pixels > 1 | method error, levels: max / p99 / mean / pixels > 1 | "
                  "L'' max °: impl. / method | "
                  "B/vertex | verified |",
                  "| --- | --- | ---: | ---: | ---: | --- | --- | --- | ---: | --- |"]
        front = set(result.get("analysis", {}).get("pareto", {}).get(sname, []))
        for n, r in s["results"].items():
            t = r["time"]
            ang = f"{_f(r['impl']['angle_max'], 3) if r['impl'] else '–'} / {_f(r['method']['angle_max'], 2)}"
            name = f"**{n}**" if n in front else n
            lines.append(f"| {name} | {_f(t['median_ms'])} ({_f(t['min_ms'])}–{_f(t['max_ms'])}) | "
                         f"{_f(t['mpix_s'], 1)} | {_f(t['ratio_tbn'])} | {_f(t['ratio_fetch'])} | {_err(r['impl'])} | "
                         f"{_err(r['method'])} | {ang} | {result['methods'][n]['bytes_per_vertex']} | "
                         f"{_f(r['verified'])} |")
        if s.get("peer"):
            p = s["peer"]
            lines.append(f"| pyrender (peer) | {_f(p['median_ms'])} ({_f(p['min_ms'])}–{_f(p['max_ms'])}) | "
                         f"{_f(p['mpix_s'], 1)} | {_f(p['median_ms'] / s['results']['tbn']['time']['median_ms'])} | "
                         f"– | not comparable | not comparable | – | 32 | – |")
        lines += ["", "Bold: on the Pareto front of frame time against method error p99. Levels: linear intensity x 255, "
              "1 = 1/255; 'pixels > 1' is the share of covered pixels more than one level off.", ""]
    lines += [ops_table(result), ""]
    return "\n".join(lines)


def ops_table(result: dict) -> str:
    rows = ["### Fragment-shader op counts (Mesa final NIR, `MESA_GLSL=dump`)", ""]
    fetch = (result["methods"].get("fetch") or {}).get("ops")
    if not any(m["ops"] for m in result["methods"].values()):
        return "\n".join(rows + ["This driver printed no NIR for these shaders, so no op counts are given."])
    model = result.get("analysis", {}).get("model", {})
    rows += ["| variant | ALU | fmul | fadd | ffma | fsin+fcos | frsq+fsqrt | fdiv+frcp | atan2 | asin | tex | "
             "fddx+fddy | other | transform ALU (vs fetch) | vertex ALU | model ns/px |",
             "| --- | " + "---: | " * 15]
    for n, meta in result["methods"].items():
        ops = meta["ops"]
        if not ops:
            rows.append(f"| {n} | " + "– | " * 15)
            continue
        f = ops["fragment"]
        delta = f["alu"] - fetch["fragment"]["alu"] if fetch else None
        mod = model.get(n, {}).get("total_ns_px")
        rows.append(f"| {n} | " + " | ".join(str(f[k]) for k in nir.KINDS) +
                    f" | {_f(delta)} | {ops.get('vertex', {}).get('alu', '–')} | {_f(mod)} |")
    rows += ["", "ALU excludes moves (mov, vecN). atan2/asin count Mesa's polynomial expansions, whose ops are "
             "already in the other columns. 'transform' = this variant's ALU minus fetch's: the cost of building "
             "the tangent space and taking L and H into it. 'model ns/px' = the counts priced at the measured "
             "per-op costs below."]
    return "\n".join(rows)


def paper_table(result: dict) -> str:
    m = result["methods"]
    fetch = (m.get("fetch") or {}).get("ops")
    if not fetch:
        return ""
    f0 = fetch["fragment"]
    rows = ["| | fmul | fadd+ffma | table look-ups (tex) | frsq (normalize) | sin/cos | atan2 / asin | all ALU |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
            "| paper, eq. 1 (tbn), L and H | 18 | 12 | 0 | 2 | 0 | 0 / 0 | – |",
            "| paper, eq. 5 (polar), L and H | 12 | 6 | 12 | 0 | 0 | not counted | – |"]
    for n in m:
        if not m[n]["ops"] or not (n in ("tbn", "polar", "tbn-deriv", "polar-vertex") or n.startswith(
                ("polar-lut1024-linear", "polar-stable", "polar-twist", "polar-safe"))):
            continue
        f = m[n]["ops"]["fragment"]
        d = {k: f[k] - f0[k] for k in f}
        rows.append(f"| measured {n} minus fetch | {d['fmul']} | {d['fadd'] + d['ffma']} | {d['tex']} | "
                    f"{d['frsq_fsqrt']} | {d['fsin_fcos']} | {d['atan']} / {d['asin']} | {d['alu']} |")
    return "\n".join(rows)


def opcost_table(costs: dict | None, latency: dict | None = None) -> str:
    if not costs:
        return "Per-op costs were not measured (--no-opcost)."
    order = ["fmul", "fadd", "frsq", "fsqrt", "fdiv", "fddx", "fsin", "fcos", "asin", "atan2", "tex-nearest",
             "tex-linear"]
    rows = ["| ns per op per pixel | " + " | ".join(order) + " | probe itself, per pixel |",
            "| --- | " + "---: | " * (len(order) + 1),
            "| throughput (independent ops) | " + " | ".join(_f(costs[k], 3) for k in order) +
            f" | {_f(costs['base'], 2)} |"]
    if latency:
        rows.append("| latency (dependent chain) | " + " | ".join(_f(latency[k], 3) for k in order) +
                    f" | {_f(latency['base'], 2)} |")
    return "\n".join(rows)


def write_csv(result: dict, path: Path) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for row in csv_rows(result):
            w.writerow(row)


def plot(result: dict, path: Path) -> bool:
    """Frame time against method error p99 per scene, Pareto front marked. False without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    scenes = list(result["scenes"].items())
    cols = 2 if len(scenes) > 1 else 1
    rows_n = (len(scenes) + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(7.5 * cols, 5.2 * rows_n), squeeze=False)
    floor = 0.01
    for ax, (sname, s) in zip(axes.flat, scenes):
        res = s["results"]
        front = result["analysis"]["pareto"][sname]
        for n, r in res.items():
            t, e = r["time"], max(r["method"]["p99"], floor)
            color = "tab:red" if n.startswith("tbn") else ("tab:gray" if n in ("flat", "fetch") else "tab:blue")
            ax.errorbar(t["median_ms"], e, xerr=[[t["median_ms"] - t["min_ms"]], [t["max_ms"] - t["median_ms"]]],
                        fmt="o", color=color, ms=7 if n in front else 4, mec="black" if n in front else color,
                        elinewidth=0.8, capsize=2)
            ax.annotate(n, (t["median_ms"], e), fontsize=6.5, xytext=(3, 3), textcoords="offset points")
        pts = sorted((res[n]["time"]["median_ms"], max(res[n]["method"]["p99"], floor)) for n in front)
        if pts:
            xs, ys = zip(*pts)
            ax.step(xs, ys, where="post", color="black", lw=0.8, ls="--", label="Pareto front")
        ax.axhline(LEVEL, color="tab:green", lw=0.8, ls=":", label="1/255 (one 8-bit level)")
        if s.get("peer"):
            ax.axvline(s["peer"]["median_ms"], color="tab:purple", lw=0.8, label="pyrender frame")
        ax.set_yscale("log")
        ax.set_xlabel("frame time, ms (median, min–max bars)")
        ax.set_ylabel("method error p99 vs reference tbn, 8-bit levels")
        ax.set_title(f"{sname}: {s['triangles']:,} triangles", fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best")
    for ax in list(axes.flat)[len(scenes):]:
        ax.axis("off")
    m = result["meta"]["machine"]
    w, h = result["meta"]["config"]["size"]
    fig.suptitle(f"polarbump_gl bench, {w}x{h}, {m['gl_renderer']}, {m['threads']} threads", fontsize=11)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def write_outputs(result: dict, out: Path) -> dict[str, Path | None]:
    out.mkdir(parents=True, exist_ok=True)
    paths = {"json": out / "bench.json", "csv": out / "bench.csv", "md": out / "bench.md", "png": out / "bench.png"}
    paths["json"].write_text(json.dumps(to_json(result), indent=1) + "\n")
    write_csv(result, paths["csv"])
    paths["md"].write_text(markdown_tables(result) + "\n")
    for s in result["scenes"].values():
        if s.get("peer_image") is not None:
            from polarbump_gl.formats.image import save_png

            paths["peer_png"] = save_png(out / "bench_peer.png", s["peer_image"][::2, ::2])
    if not plot(result, paths["png"]):
        paths["png"] = None
    return paths


# -- the report --------------------------------------------------------------------------
def write_report(result: dict, doc: Path, img_dir: Path, out_dir: Path | None = None) -> list[Path]:
    from polarbump_gl.tools.bench import report as bench_report

    return bench_report.write(result, doc, img_dir, out_dir)


# -- command line ------------------------------------------------------------------------
def add_arguments(p: argparse.ArgumentParser) -> None:
    from polarbump_gl.tools.cli import size

    p.add_argument("--quick", action="store_true", help="320x240, scenes default and sphere-pole, 5 frames, "
                   "no peer: the test suite's mode (well under a minute)")
    p.add_argument("--size", type=size, metavar="WxH", help="frame size (default 1920x1080; quick 320x240)")
    p.add_argument("--frames", type=int, help="timed frames per variant after warm-up (default 15; quick 5)")
    p.add_argument("--scenes", help=f"comma list (default {','.join(FULL_SCENES)})")
    p.add_argument("--method", default="all", help="a method, a comma list, or all (default); tbn is always added")
    p.add_argument("--filter", choices=("trilinear", "bilinear", "nearest"), default="trilinear",
                   help="normal-map filtering while timing (errors always use bilinear, which the reference emulates)")
    p.add_argument("--out", type=Path, default=Path("out/bench"), help="output folder (default out/bench)")
    p.add_argument("--docs", action="store_true", help="also write docs/benchmark.md and docs/img/bench_*.png")
    peer = p.add_mutually_exclusive_group()
    peer.add_argument("--peer", action="store_true", help="time pyrender beside ours (default in a full run)")
    peer.add_argument("--no-peer", action="store_true", help="skip pyrender")
    p.add_argument("--no-ops", action="store_true", help="skip the NIR op counts")
    p.add_argument("--no-opcost", action="store_true", help="skip the per-op cost probes")
    p.add_argument("--backend", choices=("auto", "egl", "osmesa"), default="auto")
    p.add_argument("--from-json", type=Path, metavar="BENCH.json", help="no new run: rewrite the tables, plot "
                   "and (with --docs) the report from a saved bench.json (and the bench_peer.png beside it)")


def config_from_args(args) -> Config:
    cfg = quick_config() if args.quick else Config()
    if args.size:
        cfg.size = args.size
    if args.frames is not None:
        if args.frames < 1:
            raise InputError("--frames", "must be at least 1")
        cfg.frames = args.frames
    if args.scenes:
        cfg.scenes = tuple(s.strip() for s in args.scenes.split(",") if s.strip())
        for s in cfg.scenes:
            if s != "dense":
                bench_scene(s)  # raises InputError on a bad name
    if args.method != "all":
        cfg.methods = tuple(m.name for m in parse_methods(args.method))
    cfg.filter = args.filter
    cfg.peer = (cfg.peer or args.peer) and not args.no_peer
    cfg.ops = not args.no_ops
    cfg.opcost = not args.no_opcost
    return cfg


def run(args) -> int:
    if args.from_json:
        try:
            result = json.loads(args.from_json.read_text())
        except (OSError, ValueError) as err:
            raise InputError(args.from_json, f"cannot read a bench result: {err}") from None
        pictures = args.from_json.parent  # where the run left bench_peer.png
        result["analysis"] = analyse(result)  # derived figures follow the current analysis code
    else:
        result = run_bench(config_from_args(args), Renderer(backend=args.backend))
        pictures = args.out
    paths = write_outputs(result, args.out)
    for kind, p in paths.items():
        if p is not None:
            print(f"wrote {p}")
    if paths["png"] is None:
        print('no plot: matplotlib is not installed; pip install -e ".[plot]" and rerun for bench.png')
    if args.docs:
        for p in write_report(result, Path("docs/benchmark.md"), Path("docs/img"), pictures):
            print(f"wrote {p}")
    print(summary(result))
    bad = check_finite(to_json(result))
    if bad:
        print(f"warning: non-finite figures at {', '.join(bad[:5])}", file=sys.stderr)
    return 0


def summary(result: dict) -> str:
    lines = []
    for sname, s in result["scenes"].items():
        res = s["results"]
        fast = sorted(res, key=lambda n: res[n]["time"]["median_ms"])
        peer = f", pyrender {s['peer']['median_ms']:.2f} ms" if s.get("peer") else ""
        lines.append(f"{sname}: tbn {res['tbn']['time']['median_ms']:.2f} ms{peer}; fastest {fast[0]} "
                     f"{res[fast[0]]['time']['median_ms']:.2f} ms; slowest {fast[-1]} "
                     f"{res[fast[-1]]['time']['median_ms']:.2f} ms")
        unverified = [n for n, r in res.items() if not r["verified"]]
        if unverified:
            lines.append(f"  implementation p99 over 1 level or no mirror: {', '.join(unverified)}")
    return "\n".join(lines)


def main(argv=None) -> int:
    from polarbump_gl.tools.cli import Parser
    from polarbump_gl.errors import PolarbumpError

    p = Parser(prog="python -m polarbump_gl.tools.bench.run", description=__doc__,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(p)
    args = p.parse_args(argv)
    try:
        return run(args)
    except PolarbumpError as err:
        print(f"bench: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
