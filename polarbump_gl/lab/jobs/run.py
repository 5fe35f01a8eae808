"""Whole jobs, timed as whole processes: the render command beside pyrender doing the same job,
and beside the floor (Python with numpy, moderngl and Pillow imported, one EGL context, one
clear and read-back). The page docs/jobs.md and its JSON come from one run:

    python render.py jobs --json docs/jobs.json --doc docs/jobs.md

Every round runs every job once, in an order rotated each round, so load elsewhere on the
machine lands on all of them; a ratio is the median of the per-round ratios of two jobs (the
pairs share a round). Python writes no bytecode when PYTHONDONTWRITEBYTECODE is set, which
costs each process the compile of every module it imports: the variable is removed from the
jobs' environment, and a first round, not counted, writes the caches and warms the page cache.
"""

from __future__ import annotations

import io
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl.builtin.scenes import DEFAULT_MESH
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.lab.jobs.inputs import big_gltf, big_obj
from polarbump_gl.lab.method_roles import BASELINE, FLAT
from polarbump_gl.resources import CHECKOUT_DIR

SCRIPTS = Path(__file__).resolve().parent / "scripts"
RENDER = [sys.executable, str(CHECKOUT_DIR / "render.py")]
# (name, goal text, job it is paired with or None, goal: ratio or seconds)
GOALS = {
    "default": ("default `render.py` <= 2.0x the floor", "floor-800", 2.0),
    "tbn-800": ("`--method tbn --size 800x600` <= 0.25x pyrender's job", "pyrender-800", 0.25),
    "tbn-1080": ("`--method tbn --size 1920x1080` beside pyrender's job", "pyrender-1080", None),
    "obj-1M": ("1M-triangle OBJ (vt + vn), tbn, 1920x1080 <= 3.0 s", None, 3.0),
    "obj-1M-flat": ("the same OBJ, flat (no tangents built), 1920x1080 <= 2.0 s", None, 2.0),
    "gltf-4096": ("glTF with three 4096^2 JPEG maps, tbn, 800x600 <= 1.5 s", None, 1.5),
}


def _env() -> dict:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYOPENGL_PLATFORM"] = "egl"
    return env


def _pyrender_spec(work: Path, size) -> Path:
    """The default scene's view, light and maps for pyrender_job.py, as our loader sees them."""
    scene = scene_from_file(DEFAULT_MESH, name="default")
    cam = scene.camera
    near, far = cam.near_far(scene.mesh.bounds)
    spec = {
        "mesh": str(DEFAULT_MESH),
        "normal_map": str(DEFAULT_MESH.parent / "bumps_normal.png"),
        "size": list(size),
        "view": cam.view_matrix().tolist(),
        "fov_y": float(cam.fov_y),
        "near": float(near),
        "far": float(far),
        "light_dir": [float(x) for x in scene.light.direction],
        "base_color": [float(x) for x in scene.material.base_color],
        "output": str(work / f"pyrender_{size[0]}x{size[1]}.png"),
    }
    path = work / f"pyrender_{size[0]}x{size[1]}.json"
    path.write_text(json.dumps(spec))
    return path


def job_commands(work: Path, peers: bool, big: bool) -> dict[str, list[str]]:
    out = work / "out"
    jobs = {
        "floor-800": [sys.executable, str(SCRIPTS / "floor.py"), "800", "600"],
        "default": RENDER + ["-o", f"{out}/"],
        "tbn-800": RENDER + ["--method", BASELINE, "--size", "800x600", "-o", str(out / "tbn_800.png")],
        "tbn-1080": RENDER + ["--method", BASELINE, "--size", "1920x1080", "-o", str(out / "tbn_1080.png")],
    }
    if peers:
        for size, name in (((800, 600), "pyrender-800"), ((1920, 1080), "pyrender-1080")):
            jobs[name] = [sys.executable, str(SCRIPTS / "pyrender_job.py"), str(_pyrender_spec(work, size))]
    if big:
        obj, gltf = big_obj(work), big_gltf(work)
        jobs["obj-1M"] = RENDER + ["--mesh", str(obj), "--method", BASELINE, "--size", "1920x1080"]
        jobs["obj-1M"] += ["-o", str(out / "obj.png")]
        jobs["obj-1M-flat"] = RENDER + ["--mesh", str(obj), "--method", FLAT, "--size", "1920x1080"]
        jobs["obj-1M-flat"] += ["-o", str(out / "obj_flat.png")]
        jobs["gltf-4096"] = RENDER + ["--mesh", str(gltf), "--method", BASELINE, "-o", str(out / "gltf.png")]
    return jobs


def _run(cmd: list[str], timeout: float) -> float:
    start = time.perf_counter()
    proc = subprocess.run(cmd, env=_env(), capture_output=True, text=True, timeout=timeout, cwd=str(CHECKOUT_DIR))
    seconds = time.perf_counter() - start
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or [f"exit {proc.returncode}"])[-1]
        raise RuntimeError(f"{' '.join(cmd[1:3])}: {last}")
    return seconds


def _child_json(cmd: list[str], timeout: float) -> dict:
    proc = subprocess.run(cmd, env=_env(), capture_output=True, text=True, timeout=timeout, cwd=str(CHECKOUT_DIR))
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def stages(work: Path, big: bool, timeout: float) -> dict[str, dict]:
    """Each big job's stages (lab/jobs/stages.py), in a process of its own, once."""
    cases = {"tbn-800": (str(DEFAULT_MESH), BASELINE, "800x600")}
    if big:
        cases["obj-1M"] = (str(big_obj(work)), BASELINE, "1920x1080")
        cases["obj-1M-flat"] = (str(big_obj(work)), FLAT, "1920x1080")
        cases["gltf-4096"] = (str(big_gltf(work)), BASELINE, "800x600")
    out = {}
    for name, (mesh, method, size) in cases.items():
        cmd = [
            sys.executable,
            "-m",
            "polarbump_gl.lab.jobs.stages",
            mesh,
            method,
            size,
            str(work / f"stages_{name}.png"),
            repr(time.time()),  # the stages' clock starts before the interpreter does
        ]
        out[name] = _child_json(cmd, timeout)
    return out


def png_levels(paths: list[Path], repeats: int = 5) -> list[dict]:
    """Bytes and encode time of the frames at each zlib level (Pillow's compress_level)."""
    images = [np.asarray(Image.open(p).convert("RGB")) for p in paths if p.exists()]
    rows = []
    for level in range(10):
        times, size = [], 0
        for _ in range(repeats):
            start, size = time.perf_counter(), 0
            for a in images:
                buf = io.BytesIO()
                Image.fromarray(a).save(buf, format="PNG", compress_level=level)
                size += buf.tell()
            times.append(time.perf_counter() - start)
        rows.append({"level": level, "bytes": size, "seconds": float(np.median(times))})
    return rows


def run(work: Path, rounds: int, peers: bool, big: bool, timeout: float, progress=print) -> dict:
    work.mkdir(parents=True, exist_ok=True)
    (work / "out").mkdir(exist_ok=True)
    jobs = job_commands(work, peers, big)
    names = list(jobs)
    for name in names:  # not counted: bytecode caches written, files in the page cache
        _run(jobs[name], timeout)
    seconds = {n: [] for n in names}
    for r in range(rounds):
        order = names[r % len(names) :] + names[: r % len(names)]
        for name in order:
            seconds[name].append(_run(jobs[name], timeout))
        progress(f"round {r + 1}/{rounds}: " + ", ".join(f"{n} {seconds[n][-1]:.2f} s" for n in names))
    result = {
        "machine": {"cpus": os.cpu_count(), "cpu": _cpu_name(), "load": os.getloadavg()},
        "python": sys.version.split()[0],
        "rounds": rounds,
        "jobs": {n: {"cmd": _shown(jobs[n]), "seconds": seconds[n]} for n in names},
    }
    for n in names:
        result["jobs"][n]["median"] = float(np.median(seconds[n]))
    result["goals"] = goals(result["jobs"])
    result["stages"] = stages(work, big, timeout)
    result["mipmaps"] = _child_json([sys.executable, "-m", "polarbump_gl.lab.jobs.mipmap_choice"], timeout)
    out = work / "out"
    result["png_levels"] = png_levels([out / "default_tbn.png", out / "default_polar.png", out / "default_diff.png"])
    return result


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _shown(cmd: list[str]) -> list[str]:
    """The command as the page shows it: python and the script by name, not by path."""
    return [Path(c).name if i < 2 else c for i, c in enumerate(cmd)]


def goals(jobs: dict) -> list[dict]:
    rows = []
    for name, (text, pair, goal) in GOALS.items():
        if name not in jobs:
            continue
        row = {"job": name, "goal": text, "median_s": jobs[name]["median"]}
        if pair is not None and pair in jobs:
            ratios = np.array(jobs[name]["seconds"]) / np.array(jobs[pair]["seconds"])
            row.update(pair=pair, pair_median_s=jobs[pair]["median"], ratio=float(np.median(ratios)))
            row["met"] = None if goal is None else bool(row["ratio"] <= goal)
        elif pair is None:
            row["met"] = bool(row["median_s"] <= goal)
        rows.append(row)
    return rows


def machine_line(result: dict) -> str:
    m = result["machine"]
    load = ", ".join(f"{x:.1f}" for x in m["load"])
    return f"{m['cpus']} CPUs ({m['cpu']}), Python {result['python']}, load average at the end {load}"


def write_json(result: dict, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=1) + "\n")


def default_work() -> Path:
    return Path(tempfile.gettempdir()) / "polarbump_jobs"
