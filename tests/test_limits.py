"""Robustness at the limits (issue 29), each kind pinned from the input that found it: numbers at
the float32 limit in the camera, a mesh far smaller than its distance in a batch, a palette PNG
with a broken tRNS, the process's own RLIMIT_AS (ulimit -v) and RLIMIT_FSIZE (ulimit -f). Each is
one line with exit 2, or a render (the limits are in docs/limits.md)."""

from __future__ import annotations

import io
import json
import os
import resource
import struct
import subprocess
import sys
import tempfile
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl import budget
from polarbump_gl.cli.batch.resume import png_complete
from tests.cli_run import run_cli
from tests.test_inputs import gltf_with, no_temporaries, one_line, textured_obj

pytestmark = pytest.mark.gl

ROOT = Path(__file__).parents[1]


# -- 1. numbers at the float32 limit make a camera with no depth range ------------------------------------
@pytest.mark.parametrize(
    ("option", "line"),
    [
        ("--eye=1e38,0,0", "eye (1e+38, 0, 0) is beyond 1e+19"),
        ("--target=1e38,0,0", "target (1e+38, 0, 0) is beyond 1e+19"),
        ("--eye=-3.4e38,0,0", "eye (-3.4e+38, 0, 0) is beyond 1e+19"),
    ],
)
def test_an_eye_or_target_at_the_float32_limit_is_one_line(tmp_path, capsys, option, line):
    """Was ZeroDivisionError in Camera.projection_matrix: the products overflowed into near == far."""
    code, _, err = run_cli(capsys, option, "--size", "7x3", "-o", tmp_path / "a.png")
    assert one_line(code, err) == (
        f"render.py: error: camera: {line}, the limit of a position on the GPU (float32 squares the view vector)"
    )
    assert list(tmp_path.iterdir()) == []


def test_an_eye_far_from_a_unit_mesh_renders_background(tmp_path, capsys, caplog):
    """1e18 away the default mesh is far below a pixel: a render of the background, with the warning."""
    code, _, err = run_cli(capsys, "--eye=1e18,0,0", "--size", "7x3", "--method", "tbn", "-o", tmp_path / "a.png")
    assert code == 0, err
    assert "no pixel of default is in view" in caplog.text
    px = np.asarray(Image.open(tmp_path / "a.png"))
    assert (px == np.rint(np.array([0.12, 0.12, 0.14]) * 255)).all()  # the background, exactly


# -- 2. a mesh so small its framing divided by zero, in a batch --------------------------------------------
def _tiny_obj(folder: Path, scale: float) -> Path:
    folder.mkdir(exist_ok=True)
    s = repr(scale)
    (folder / "mesh.obj").write_text(
        f"v 0 0 0\nv {s} 0 0\nv {s} {s} 0\nv 0 {s} 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"
    )
    return folder / "mesh.obj"


def test_a_batch_mesh_near_1e_30_beside_node_scales_of_1000_renders(tmp_path, capsys):
    """Was 'item 2 (models/mesh.obj): ZeroDivisionError: float division by zero': with the item's
    eye 3.7 away, near rounded to far. Now every item renders; the tiny mesh framed by itself
    renders as the same mesh at unit size does."""
    tiny = _tiny_obj(tmp_path / "models", 1e-30)
    unit = _tiny_obj(tmp_path / "unit", 1.0)
    big = gltf_with(tmp_path, lambda doc: doc["nodes"][0].update(scale=[1000.0] * 3))
    items = [
        {"mesh": str(big), "method": "tbn", "size": "32x24"},
        {"mesh": str(tiny), "method": "tbn", "size": "32x24", "eye": [-2, 1, 3], "output": "eye/"},
        {"mesh": str(tiny), "method": "tbn", "size": "32x24", "output": "framed/"},
        {"mesh": str(unit), "method": "tbn", "size": "32x24", "output": "unit/"},
    ]
    (tmp_path / "b.json").write_text(json.dumps(items))
    code, _, err = run_cli(capsys, "batch", tmp_path / "b.json", "--out", tmp_path / "out")
    assert code == 0, err
    assert "failed" not in err
    eye = np.asarray(Image.open(tmp_path / "out/eye/mesh_tbn.png"))
    assert (eye == np.rint(np.array([0.12, 0.12, 0.14]) * 255)).all()  # 1e-30 across, 3.7 away: below a pixel
    framed = np.asarray(Image.open(tmp_path / "out/framed/mesh_tbn.png")).astype(int)
    same = np.asarray(Image.open(tmp_path / "out/unit/mesh_tbn.png")).astype(int)
    assert (framed != same[0, 0]).any(axis=2).mean() > 0.3  # the mesh covers the frame
    assert np.abs(framed - same).max() <= 1  # scale-free shading; 1 level: float32 rounding at 1e-30


def test_a_mesh_below_float32s_reach_is_one_line(tmp_path, capsys):
    """1e-34 across, the quad's pixels differ from the unit quad's by up to 141 levels on llvmpipe:
    refused, where 1e-30 (above) renders as the unit quad does."""
    tiny = _tiny_obj(tmp_path, 1e-34)
    code, _, err = run_cli(capsys, "--mesh", tiny, "--size", "32x24", "-o", tmp_path / "o.png")
    assert one_line(code, err) == (
        f"render.py: error: {tiny}: the mesh is 1e-34 across; the limit is 1e-30 (float32 on the GPU loses smaller shapes)"
    )


# -- 3. a palette PNG with a broken tRNS chunk as map_Kd ----------------------------------------------
def _chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))


def broken_trns_png() -> bytes:
    """A 7x1 palette image whose tRNS holds 300 alphas (junk past the palette's 7 entries)."""
    img = Image.fromarray(np.arange(7, dtype=np.uint8).reshape(1, 7), "P")
    img.putpalette([v for i in range(7) for v in (i * 30, 255 - i * 30, 128)])
    b = io.BytesIO()
    img.save(b, format="PNG")
    data = b.getvalue()
    at = data.index(b"IDAT") - 4
    return data[:at] + _chunk(b"tRNS", bytes(300)) + data[at:]


def test_a_palette_png_with_a_broken_trns_as_map_kd_is_one_line(tmp_path, capsys):
    """Was Pillow's 'ValueError: palette index out of range' from textures.image_to_array."""
    (tmp_path / "p.png").write_bytes(broken_trns_png())
    obj = textured_obj(tmp_path, "newmtl mat\nmap_Kd p.png\n")
    code, _, err = run_cli(capsys, "--mesh", obj, "--size", "64x48", "-o", tmp_path / "o.png")
    assert one_line(code, err) == (
        f"render.py: error: {tmp_path / 'p.png'}: cannot decode palette image "
        "(palette index out of range; a broken PLTE or tRNS chunk)"
    )
    assert not list(tmp_path.glob("o*.png"))


# -- 4. the process's own limits: RLIMIT_AS ----------------------------------------------------------------
def _run_limited(args, limit: int, kind: int, env=None, cwd=None) -> tuple[subprocess.CompletedProcess, float]:
    """render.py in a subprocess under one resource limit (set in the child, before exec); the
    result and the child's peak RSS in MB (its own, from wait4)."""

    def limit_child():
        resource.setrlimit(kind, (limit, limit))

    cmd = [sys.executable, str(ROOT / "render.py"), *map(str, args)]
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        child = subprocess.Popen(cmd, preexec_fn=limit_child, stdout=out, stderr=err, text=True, env=env, cwd=cwd)
        _, status, usage = os.wait4(child.pid, 0)  # reaped here, for its own rusage
        child.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        return subprocess.CompletedProcess(cmd, child.returncode, out.read(), err.read()), usage.ru_maxrss / 1024


AS_LIMIT = 4_000_000 * 1024  # ulimit -v 4000000 (KiB)


@pytest.mark.parametrize("backend", ["auto", "osmesa"])
def test_under_ulimit_v_an_8192_frame_is_refused_before_allocating(tmp_path, backend):
    """Was 'MemoryError: Unable to allocate 768. MiB' in encode_srgb8 under a 4 GiB RLIMIT_AS: the
    budget read physical memory only. Refused from the estimate: the child never grew past a
    few hundred MB (the GL context and NumPy), far from the 5.1 GiB frame."""
    proc, peak_mb = _run_limited(
        ["--size", "8192x8192", "--backend", backend, "--method", "tbn", "-o", tmp_path / "o.png"],
        AS_LIMIT,
        resource.RLIMIT_AS,
    )
    assert peak_mb < 1024, peak_mb  # under one float RGBA attachment (1 GiB): nothing of the frame allocated
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert lines[0].startswith(
        "render.py: error: frame size 8192x8192: a 8192x8192 frame needs about 5.1 GiB, over the memory budget of "
    ), lines[0]
    assert lines[0].endswith(" (50% of the address space RLIMIT_AS (ulimit -v) leaves); set "
                             "POLARBUMP_MEMORY_BUDGET (e.g. 8G) to change it"), lines[0]  # fmt: skip
    assert list(tmp_path.iterdir()) == []


def test_a_memory_error_past_the_budget_is_one_line_naming_the_stage(tmp_path):
    """The last resort: with the budget raised past what ulimit -v leaves, the allocation fails,
    and the MemoryError is one line naming the stage and the knobs, exit 2."""
    env = {**_env(), budget.ENV: "100G"}
    proc, _ = _run_limited(
        ["--size", "8192x8192", "--method", "tbn", "-o", tmp_path / "o.png"], AS_LIMIT, resource.RLIMIT_AS, env
    )
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert lines[0].startswith("render.py: error: out of memory while "), lines[0]
    assert "8192x8192 frame" in lines[0] and "RLIMIT_AS (ulimit -v)" in lines[0], lines[0]
    assert lines[0].endswith(
        "use a smaller --size or map, or set POLARBUMP_MEMORY_BUDGET lower (e.g. 1G) so that the stage is "
        "refused before it allocates"
    )
    no_temporaries(tmp_path)
    assert not (tmp_path / "o.png").exists()


def test_in_a_batch_a_memory_error_is_that_items_failure(tmp_path):
    env = {**_env(), budget.ENV: "100G"}
    items = [{"scene": "plane", "size": "8192x8192", "method": "tbn"}, {"scene": "plane", "size": "32x24", "name": "p"}]
    (tmp_path / "b.json").write_text(json.dumps(items))
    proc, _ = _run_limited(["batch", tmp_path / "b.json", "--out", tmp_path / "o"], AS_LIMIT, resource.RLIMIT_AS, env)
    assert proc.returncode == 1, proc.stderr
    failed = [ln for ln in proc.stderr.splitlines() if "failed: item" in ln]
    assert len(failed) == 1 and failed[0].startswith("render.py batch: failed: item 1 (plane): out of memory while ")
    assert png_complete(tmp_path / "o/p_polar.png", (32, 24))


def _env() -> dict:
    return dict(os.environ)


@pytest.mark.parametrize(
    ("limit", "in_use", "what"),
    [
        (resource.RLIMIT_AS, "VmSize", "the address space RLIMIT_AS (ulimit -v) leaves"),
        (resource.RLIMIT_DATA, "VmData", "the data RLIMIT_DATA (ulimit -d) leaves"),
    ],
)
def test_the_budget_is_the_smallest_limit_less_what_is_mapped(limit, in_use, what):
    """RLIMIT_AS less VmSize (the limit is on the whole address space), RLIMIT_DATA less VmData."""
    code = (
        "from polarbump_gl import budget; import resource; "
        f"left, what = budget.memory_limits()[0]; soft = resource.getrlimit({limit})[0]; "
        f"used = budget._status_bytes({in_use!r}); print(left, soft - used, budget.budget_bytes(), what)"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code],
        preexec_fn=lambda: resource.setrlimit(limit, (AS_LIMIT, AS_LIMIT)),
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    left, expect, total, *said = proc.stdout.split()
    assert " ".join(said) == what, proc.stderr
    # the two reads of /proc/self/status are a few lines apart: within 1 MiB of each other
    assert abs(int(left) - int(expect)) < 1 << 20 and 0 < int(left) < AS_LIMIT
    assert abs(int(total) - int(left) // 2) < 1 << 20  # DEFAULT_FRACTION of it


# -- 5. writes under RLIMIT_FSIZE -------------------------------------------------------------------
FSIZE = 2000  # bytes: a 160x120 frame's PNG is larger, a 16x12 one smaller


def test_a_frame_past_ulimit_f_is_one_line_and_leaves_nothing(tmp_path):
    """SIGXFSZ would kill the process with its temporary file left; ignored, the write gets EFBIG."""
    obj = textured_obj(tmp_path, "newmtl mat\nKd 0.8 0.8 0.8\n")
    (tmp_path / "n.png").write_bytes((ROOT / "assets/bumps_normal.png").read_bytes())
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    args = ["--mesh", obj, "--normal-map", tmp_path / "n.png", "--size", "160x120", "--method", "tbn"]
    proc, _ = _run_limited([*args, "-o", tmp_path / "o.png"], FSIZE, resource.RLIMIT_FSIZE)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and lines == [f"render.py: error: {tmp_path / 'o.png'}: cannot write (File too large)"]
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before  # nothing left, no input touched


def test_a_batch_past_ulimit_f_records_the_item_and_resume_completes_it(tmp_path):
    items = [{"scene": "plane", "size": "16x12", "method": "tbn"}, {"scene": "torus", "size": "160x120"}]
    (tmp_path / "b.json").write_text(json.dumps(items))
    out = tmp_path / "o"
    proc, _ = _run_limited(["batch", tmp_path / "b.json", "--out", out], FSIZE, resource.RLIMIT_FSIZE, cwd=tmp_path)
    assert proc.returncode == 1, proc.stderr
    failed = [ln for ln in proc.stderr.splitlines() if "failed: item" in ln]
    assert failed == [
        f"render.py batch: failed: item 2 (torus): {out / 'torus_tbn.png'}: cannot write (File too large)"
    ]
    assert png_complete(out / "plane_tbn.png", (16, 12))
    assert sorted(p.name for p in out.iterdir()) == ["plane_tbn.png"]  # no partial or temporary file
    again = subprocess.run(
        [sys.executable, str(ROOT / "render.py"), "batch", str(tmp_path / "b.json"), "--out", str(out), "--resume"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert again.returncode == 0, again.stderr
    assert "2 frames written, 1 skipped" in again.stdout, again.stdout
    for name in ("torus_tbn.png", "torus_polar.png"):
        assert png_complete(out / name, (160, 120))


def test_a_full_disk_is_one_line_and_leaves_nothing(tmp_path, capsys, monkeypatch):
    """ENOSPC, simulated (no small file system to fill here): the PNG writer writes part of the
    file and fails as a full disk makes it; the temporary file goes, nothing else is written."""
    import errno

    def full(self, fp, *args, **kwargs):
        Path(fp).write_bytes(b"\x89PNG partial")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Image.Image, "save", full)
    code, _, err = run_cli(capsys, "--scene", "plane", "--size", "32x24", "--method", "tbn", "-o", tmp_path / "o.png")
    assert one_line(code, err) == f"render.py: error: {tmp_path / 'o.png'}: cannot write (No space left on device)"
    assert list(tmp_path.iterdir()) == []
