"""The soak test: one Renderer in one process draws frames of varied scenes, sizes and methods, a
new Scene read from a file every third frame, as a batch worker or a Ray actor does; its RSS after
the warm-up must stay within a bound. `-m slow` runs 1,500 frames (the count of issue 29's
measurement); the default run, and so .ci/run, a short form of 300.

The bound, SOAK_GROWTH_MB: measured here (2 cores shared with other jobs, llvmpipe), 1,500 frames
held 230.9 MB after a 200-frame warm-up and at most 242.1 MB after it (+11.1 MB), the rise all
before frame 700 (the last shader variants and NumPy's and the allocator's pools reaching their
working size), within 3 MB from there to the end. 24 MB is twice the measured rise; a leak of
30 kB a frame (a 64x48 float target and its depth are 61 kB, a scene's buffers and maps more, a GL
context 1-2 MB) passes it within 800 frames.
"""

from __future__ import annotations

import gc
import os
from pathlib import Path

import numpy as np
import pytest

from polarbump_gl import METHODS, Renderer, builtin_scene, scene_from_file
from polarbump_gl.builtin.primitives import plane, torus
from polarbump_gl.formats.gltf.writer import write_glb
from polarbump_gl.formats.obj.writer import write_obj

pytestmark = pytest.mark.gl

ROOT = Path(__file__).parents[1]
SOAK_GROWTH_MB = 24.0
SIZES = [(64, 48), (32, 24), (80, 60), (48, 48), (17, 9), (96, 72)]  # more than Renderer keeps targets for
BUILTIN = ["sphere-pole", "plane"]  # small ones: the run's time goes to drawing, not to 100k-vertex meshes


def rss_mb() -> float:
    with open("/proc/self/status") as f:
        return next(int(ln.split()[1]) / 1024 for ln in f if ln.startswith("VmRSS:"))


def soak_files(folder: Path) -> list[Path]:
    """The files a new Scene is read from: the shipped GLB (with its TANGENT attribute), a torus
    OBJ with a normal map and a colour map, and a plane GLB written here."""
    from PIL import Image

    rng = np.random.default_rng(7)
    normal = np.full((32, 32, 3), (128, 128, 255), np.uint8)
    normal[:, ::4] = (170, 128, 235)
    Image.fromarray(normal).save(folder / "n.png")
    Image.fromarray(rng.integers(0, 256, (16, 16, 3), dtype=np.uint8)).save(folder / "c.png")
    write_obj(folder / "t.obj", [torus(1.0, 0.35, 24, 12)], "t.mtl", "mat")
    (folder / "t.mtl").write_text("newmtl mat\nKd 0.8 0.8 0.8\nnorm n.png\nmap_Kd c.png\n")
    write_glb(folder / "p.glb", [(plane(2.0, 4), 0)], [{"name": "m", "normal_png": (folder / "n.png").read_bytes()}])
    return [ROOT / "assets/example.glb", folder / "t.obj", folder / "p.glb"]


def soak(frames: int, folder: Path, warmup: int) -> tuple[list[float], dict]:
    """Draw `frames` frames; RSS after each frame from `warmup` on, and the first frame of each
    (file, method, size) drawn twice, for the determinism check."""
    files = soak_files(folder)
    methods = list(METHODS)
    renderer = Renderer()
    scene = builtin_scene("default")
    rss, seen, again = [], {}, {}
    for i in range(frames):
        if i % 3 == 0:  # a new Scene from a file, as a batch item brings
            path = files[(i // 3) % len(files)]
            scene, key_scene = scene_from_file(path), path.name
        elif i % 3 == 1:
            name = BUILTIN[(i // 3) % len(BUILTIN)]
            scene, key_scene = builtin_scene(name), name
        method, size = methods[(i * 7) % len(methods)], SIZES[(i * 5) % len(SIZES)]
        frame = renderer.render(scene, method, size, "trilinear" if i % 2 else "bilinear")
        covered = frame.color[frame.mask]
        assert frame.color.shape == (size[1], size[0], 3) and np.isfinite(covered).all(), (i, key_scene, method)
        key = (key_scene, method, size, i % 2)
        if key not in seen:
            seen[key] = frame.color.copy()
        elif key not in again:
            again[key] = (seen[key], frame.color)
        if i >= warmup:
            if i == warmup:
                gc.collect()
            rss.append(rss_mb())
    return rss, again


def _check(frames: int, warmup: int, tmp_path: Path) -> None:
    rss, again = soak(frames, tmp_path, warmup)
    growth = max(rss) - rss[0]
    print(f"soak {frames} frames: RSS {rss[0]:.1f} MB after the warm-up, at most {max(rss):.1f} MB (+{growth:.1f})")
    assert growth <= SOAK_GROWTH_MB, f"RSS grew {growth:.1f} MB after the warm-up (bound {SOAK_GROWTH_MB} MB)"
    assert len(again) >= 20  # enough repeats to mean something
    for first, later in again.values():  # the same draw later in the run: state left by others changed nothing
        # the same inputs on the same renderer: equal but for a float32 ulp of slack (1e-6 of a unit value)
        assert np.abs(first - later).max() <= 1e-6


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="RSS is read from Linux /proc")
def test_soak_300_frames_hold_rss(tmp_path):
    _check(300, 150, tmp_path)


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="RSS is read from Linux /proc")
def test_soak_1500_frames_hold_rss(tmp_path):
    _check(1500, 200, tmp_path)
