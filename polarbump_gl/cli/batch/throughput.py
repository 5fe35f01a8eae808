"""Batch scaling: frames per second of render.py batch on one turntable list, for the local
engine with 1 and 2 jobs and for Ray with 1 and 2 workers, and the per-frame costs from which a
cluster's throughput is estimated (docs/batch.md).

    python render.py batch-bench                        # 96 frames, 320x240, 2 rounds
    python render.py batch-bench --frames 24 --rounds 1 # a quick look

Every configuration renders the same list (the default scene, method polar, a --frames turntable)
into a fresh folder through batch.core.run_batch, as `render.py batch` does; the four run interleaved,
forward then reversed in the next round, and each figure is the median over rounds. Ray is
started once (ray.init, timed); each Ray run starts its own actors (timed: actor process + GL
context). Per-frame costs are timed in this process, medians over --samples frames: render
(draw + finish + read back), encode (sRGB + PNG), write (temporary file + rename). Needs the
`cluster` extra. Writes a Markdown report on stdout and the figures as JSON (--json).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from polarbump_gl.cli.batch.core import run_batch
from polarbump_gl.cli.batch.engine_local import LocalEngine
from polarbump_gl.cli.batch.engine_ray import RayEngine, encode_png, import_ray
from polarbump_gl.cli.options import build_render_parser, size
from polarbump_gl.cli.scene_args import scene_from_args
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.gl.context import describe
from polarbump_gl.gl.renderer import Renderer

CONFIGS = (("local", 1), ("local", 2), ("ray", 1), ("ray", 2))
METHOD = "polar"
BIG = (1920, 1080)  # the per-frame costs at a size a GPU user renders


def frame_costs(renderer: Renderer, size: tuple[int, int], samples: int, folder: Path) -> dict:
    """Median seconds per frame of each stage, and the PNG's size in bytes."""
    scene = scene_from_args(build_render_parser().parse_args([]))
    renderer.render(scene, METHOD, size)  # warm-up: compile, upload
    times: dict[str, list] = {"render_s": [], "srgb_s": [], "png_s": [], "write_s": [], "png_bytes": []}
    for i in range(samples):
        t0 = time.perf_counter()
        frame = renderer.render(scene, METHOD, size)
        t1 = time.perf_counter()
        pixels = to_srgb8(frame.color, frame.mask)
        t2 = time.perf_counter()
        data = encode_png(pixels)
        t3 = time.perf_counter()
        write_atomic(folder / f"f{i}.png", lambda tmp, d=data: tmp.write_bytes(d))
        t4 = time.perf_counter()
        for key, value in zip(times, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, len(data))):
            times[key].append(value)
    costs = {key: statistics.median(v) for key, v in times.items()}
    costs["encode_s"] = statistics.median(a + b for a, b in zip(times["srgb_s"], times["png_s"]))
    return costs


class Echo:
    """A Ray actor that returns a frame's worth of bytes: Ray's own cost per frame, nothing rendered."""

    def frame(self, nbytes: int) -> bytes:
        return bytes(nbytes)


def ray_round_trip(ray, nbytes: int, calls: int) -> float:
    """Seconds per call through one actor, two calls queued as the engine queues frames."""
    actor = ray.remote(num_cpus=1)(Echo).remote()
    ray.get(actor.frame.remote(1))
    start = time.perf_counter()
    queue = [actor.frame.remote(nbytes) for _ in range(2)]
    for _ in range(calls):
        done, queue = queue[0], queue[1:] + [actor.frame.remote(nbytes)]
        ray.get(done)
    ray.get(queue)
    seconds = (time.perf_counter() - start) / (calls + 2)
    ray.kill(actor)
    return seconds


def one_run(engine: str, n: int, lst: Path, out: Path) -> dict:
    with open(os.devnull, "w") as quiet:
        eng = RayEngine(workers=n, log=quiet) if engine == "ray" else LocalEngine(jobs=n)
        start = time.perf_counter()
        items, written, _ = run_batch(lst, out, eng, stream=quiet)
        wall = time.perf_counter() - start
    bad = [it.error for it in items if it.error]
    if bad:
        raise RuntimeError(f"{engine} x{n}: {bad[0]}")
    run = {"wall_s": wall, "frames": written}
    if isinstance(eng, RayEngine):
        run["startup_s"] = eng.stats.startup_s
        run["workers"] = eng.stats.workers
    return run


def measure(frames: int, size_: tuple[int, int], rounds: int, samples: int) -> dict:
    ray = import_ray()
    folder = Path(tempfile.mkdtemp(prefix="batch_bench_"))
    lst = folder / "list.json"
    lst.write_text(
        json.dumps({"defaults": {"size": f"{size_[0]}x{size_[1]}", "method": METHOD}, "items": [{"turntable": frames}]})
    )
    t0 = time.perf_counter()
    ray.init(num_cpus=os.cpu_count(), log_to_driver=False, logging_level="WARNING", include_dashboard=False)
    init_s = time.perf_counter() - t0
    runs: dict[str, list] = {f"{e}{n}": [] for e, n in CONFIGS}
    load = [os.getloadavg()[0]]
    try:
        for r in range(rounds):
            order = CONFIGS if r % 2 == 0 else CONFIGS[::-1]
            for engine, n in order:
                res = one_run(engine, n, lst, folder / f"out_{engine}{n}_{r}")
                if res["frames"] != frames:
                    raise RuntimeError(f"{engine} x{n} wrote {res['frames']} of {frames} frames")
                runs[f"{engine}{n}"].append(res)
                load.append(os.getloadavg()[0])
        renderer = Renderer()
        try:
            costs = {
                "bench": frame_costs(renderer, size_, samples, folder),
                "big": frame_costs(renderer, BIG, max(3, samples // 4), folder),
            }
            gl = describe(renderer.ctx)
        finally:
            renderer.release()
        for c in costs.values():
            c["ray_s"] = ray_round_trip(ray, int(c["png_bytes"]), 4 * samples)
    finally:
        ray.shutdown()
    med = statistics.median
    table = {}
    for key, rs in runs.items():
        wall = med(r["wall_s"] for r in rs)
        row = {"wall_s": wall, "fps": frames / wall}
        if key.startswith("ray"):
            start = med(r["startup_s"] for r in rs)
            row.update(startup_s=start, steady_fps=frames / (wall - start))
        table[key] = row
    local_frame = table["local1"]["wall_s"] / frames
    ray_frame = (table["ray1"]["wall_s"] - table["ray1"]["startup_s"]) / frames
    return {
        "frames": frames,
        "size": list(size_),
        "rounds": rounds,
        "gl": gl,
        "cpus": os.cpu_count(),
        "load_avg_1min": [round(x, 2) for x in load],
        "ray_init_s": init_s,
        "runs": runs,
        "table": table,
        "ray_overhead_per_frame_s": ray_frame - local_frame,
        "costs": costs,
    }


def cluster_estimate(res: dict, gpus: int, render_s: float, link_bytes_s: float) -> dict:
    """frames/s of G GPU actors at 1920x1080 from the measured per-frame costs: the least of what
    the actors render and encode, what the driver receives and writes, and what its link carries."""
    big = res["costs"]["big"]
    actors = gpus / (render_s + big["encode_s"])
    driver = 1.0 / (big["write_s"] + big["ray_s"])
    link = link_bytes_s / big["png_bytes"]
    return {"actors": actors, "driver": driver, "link": link, "fps": min(actors, driver, link)}


def report(res: dict) -> str:
    t, f = res["table"], res["frames"]
    lines = [
        f"{f} frames of {res['size'][0]}x{res['size'][1]}, method {METHOD}, default scene; {res['cpus']} CPUs, {res['gl']}.",
        f"Medians over {res['rounds']} interleaved rounds; 1-minute load average during the run: "
        f"{min(res['load_avg_1min']):.2f} to {max(res['load_avg_1min']):.2f} (the machine is shared).",
        "",
        "| engine | processes | wall s | frames/s | vs local 1 job |",
        "| --- | --- | --- | --- | --- |",
    ]
    for key, label in (
        ("local1", "local, --jobs 1"),
        ("local2", "local, --jobs 2"),
        ("ray1", "ray, --workers 1"),
        ("ray2", "ray, --workers 2"),
    ):
        row = t[key]
        lines.append(
            f"| {label} | {key[-1]} | {row['wall_s']:.2f} | {row['fps']:.1f} | {row['fps'] / t['local1']['fps']:.2f}x |"
        )
    lines += [
        "",
        f"Ray start-up: ray.init starting a local cluster {res['ray_init_s']:.2f} s (once); actors up with their GL "
        f"context {t['ray1']['startup_s']:.2f} s (1 worker) and {t['ray2']['startup_s']:.2f} s (2 workers) into each run. "
        f"Past start-up Ray renders {t['ray1']['steady_fps']:.1f} and {t['ray2']['steady_fps']:.1f} frames/s; "
        f"wall clock per frame against the local loop with 1 job: {res['ray_overhead_per_frame_s'] * 1000:+.1f} ms "
        "(below zero where the driver writing overlaps the actor rendering). "
        "Ray's own cost per frame, an actor returning a PNG's worth of bytes, two calls queued: "
        f"{res['costs']['bench']['ray_s'] * 1000:.2f} ms at {res['size'][0]}x{res['size'][1]}, "
        f"{res['costs']['big']['ray_s'] * 1000:.2f} ms at {BIG[0]}x{BIG[1]}.",
        "",
        "| per frame (llvmpipe, one process) | render ms | sRGB ms | PNG encode ms | write ms | Ray round trip ms | PNG KiB |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for key, (w, h) in (("bench", res["size"]), ("big", BIG)):
        c = res["costs"][key]
        lines.append(
            f"| {w}x{h} | {c['render_s'] * 1000:.1f} | {c['srgb_s'] * 1000:.1f} | {c['png_s'] * 1000:.1f} "
            f"| {c['write_s'] * 1000:.2f} | {c['ray_s'] * 1000:.2f} | {c['png_bytes'] / 1024:.0f} |"
        )
    c = res["costs"]["big"]
    lines += [
        "",
        f"A cluster at 1920x1080, from these costs with the render itself free (an upper bound: on a GPU it is "
        f"not, and the actor rate below is then gpus / (render + {c['encode_s'] * 1000:.0f} ms)), the driver "
        "writing to its own disk, and a 10 Gbit/s link into the driver:",
        "",
        "| GPU actors | actors' bound f/s | driver's bound f/s | link's bound f/s | frames/s |",
        "| --- | --- | --- | --- | --- |",
    ]
    for gpus in (1, 4, 16, 64):
        e = cluster_estimate(res, gpus, 0.0, 1.25e9)
        lines.append(f"| {gpus} | {e['actors']:.0f} | {e['driver']:.0f} | {e['link']:.0f} | {e['fps']:.0f} |")
    return "\n".join(lines) + "\n"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--frames", type=int, default=96, help="turntable frames (default 96)")
    p.add_argument("--size", type=size, default=size("320x240"), metavar="WxH", help="frame size (default 320x240)")
    p.add_argument("--rounds", type=int, default=2, help="interleaved rounds (default 2)")
    p.add_argument("--samples", type=int, default=24, help="frames timed per stage (default 24)")
    p.add_argument(
        "--json", type=Path, default=Path("out/batch_bench.json"), help="figures (default out/batch_bench.json)"
    )


def run(a: argparse.Namespace) -> int:
    res = measure(a.frames, a.size, a.rounds, a.samples)
    a.json.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(a.json, lambda tmp: tmp.write_text(json.dumps(res, indent=2) + "\n"))
    sys.stdout.write(report(res))
    print(f"wrote {a.json}")
    return 0
