"""How each cost grows with the mesh and the map: the table in docs/scaling.md.

    python render.py scaling run --json out/scaling.json       # the table (~5 min)
    python render.py scaling compare --json out/compare.json   # parsers and PNG decoders
    python render.py scaling goals --baseline DIR --json out/goals.json
    python render.py scaling report out/*.json -o docs/scaling.md

`run` measures every case in a child process of its own (lab/scaling/cases.py), so its peak
memory (tracemalloc's traced peak and the process's ru_maxrss) is the case's alone. `compare`
times, in one process and interleaved, every OBJ reader and PNG decoder that is installed.
`goals` times whole processes (`python render.py ...`) of this checkout and of a baseline
checkout (DIR, with its own .venv), interleaved, and keeps the medians.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from polarbump_gl.lab.method_roles import BASELINE, FLAT
from polarbump_gl.lab.scaling.cases import MESH_KINDS, make_map, make_meshes, side_for
from polarbump_gl.lab.scaling.report import write_report
from polarbump_gl.progress import Progress

SIZES = {"10k": 10_000, "100k": 100_000, "1M": 1_000_000, "4M": 4_000_000}
MAPS = [(1024, 8), (4096, 8), (8192, 8), (4096, 16)]


def _child(case: dict, timeout: float) -> dict:
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(case, f)
    try:
        out = subprocess.run(
            [sys.executable, "-m", "polarbump_gl.lab.scaling.cases", f.name],
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return {"error": f"over {timeout:.0f} s"}
    finally:
        os.unlink(f.name)
    if out.returncode != 0:
        return {"error": (out.stderr.strip().splitlines() or [f"exit {out.returncode}"])[-1]}
    return json.loads(out.stdout.strip().splitlines()[-1])


def cmd_run(args) -> int:
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    sizes = [s for s in args.sizes.split(",") if s]
    kinds = list(MESH_KINDS)
    cases = [(s, k) for s in sizes for k in kinds]
    bar = Progress(len(cases) + len(MAPS), "cases")
    results = {"meshes": [], "maps": [], "machine": _machine()}
    for size in sizes:
        files = make_meshes(work, SIZES[size], kinds)
        for kind in kinds:
            base, _, method = kind.partition(":")
            res = _child({"kind": "mesh", "path": str(files[base]), "method": method or BASELINE}, args.timeout)
            results["meshes"].append({"size": size, "kind": kind, **res})
            bar.update(1, f"{size} {kind}")
    for side, bits in MAPS:
        res = _child({"kind": "map", "path": str(make_map(work, side, bits))}, args.timeout)
        results["maps"].append({"side": side, "bits": bits, **res})
        bar.update(1, f"map {side}^2 {bits}-bit")
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(results, indent=1))
    print(f"wrote {args.json}")
    return 0


def _machine() -> dict:
    return {"cpus": os.cpu_count(), "python": sys.version.split()[0], "numpy": np.__version__}


# -- compare: parsers and decoders --------------------------------------------------------
def _obj_readers() -> dict:
    from polarbump_gl.formats.obj.reader import read_obj

    readers = {"polarbump obj_fast (NumPy)": read_obj}
    try:
        import trimesh

        readers["trimesh.load (4.x/5.x OBJ)"] = lambda p: trimesh.load(p, process=False)
    except ImportError:
        pass
    try:
        import open3d

        readers["open3d read_triangle_mesh (C++)"] = lambda p: open3d.io.read_triangle_mesh(str(p))
    except ImportError:
        pass
    try:
        import pymeshlab

        def meshlab(p):
            ms = pymeshlab.MeshSet()
            ms.load_new_mesh(str(p))
            return ms.current_mesh().vertex_matrix()

        readers["pymeshlab (C++ vcglib)"] = meshlab
    except ImportError:
        pass
    try:
        import meshio

        readers["meshio.read"] = lambda p: meshio.read(p)
    except ImportError:
        pass
    return readers


def _png_readers(bits: int) -> dict:
    from PIL import Image

    from polarbump_gl.formats.maps.png16 import read_png16

    readers = {"png16.py (NumPy)": read_png16} if bits == 16 else {"Pillow": lambda p: np.asarray(Image.open(p))}
    try:
        import pyspng

        readers["pyspng (libspng)"] = lambda p: pyspng.load(Path(p).read_bytes())
    except ImportError:
        pass
    try:
        import cv2

        readers["opencv-headless imread"] = lambda p: cv2.imread(str(p), cv2.IMREAD_UNCHANGED)
    except ImportError:
        pass
    try:
        import png

        readers["pypng (pure Python)"] = lambda p: list(png.Reader(filename=str(p)).asDirect()[2])
    except ImportError:
        pass
    return readers


def _pngs(work: Path) -> list[tuple[str, Path]]:
    """The maps the decoders are timed on. write_png16 uses filter 0 only; files from libpng
    (written here through OpenCV when it is installed) mix all five filters, as users' do."""
    out = []
    for side in (1024, 4096):
        p16 = make_map(work, side, 16)
        out.append((f"{side}^2 16-bit RGB, filter 0 (write_png16)", p16))
        try:
            import cv2

            lib = work / f"normal{side}_16_libpng.png"
            if not lib.is_file():
                from polarbump_gl.formats.maps.png16 import read_png16

                cv2.imwrite(str(lib), read_png16(p16)[:, :, ::-1])
            out.append((f"{side}^2 16-bit RGB, adaptive filters (libpng)", lib))
        except ImportError:
            pass
        paeth = work / f"normal{side}_16_paeth.png"
        if not paeth.is_file():
            _write_paeth16(paeth, p16)
        out.append((f"{side}^2 16-bit RGB, Paeth on every row", paeth))
    out.append(("4096^2 8-bit RGB (Pillow-written)", make_map(work, 4096, 8)))
    return out


def _write_paeth16(path: Path, source: Path) -> None:
    """The map of `source` re-encoded with filter 4 (Paeth) on every row: the worst case of
    png16.py's general path (the anti-diagonal sweep)."""
    import struct
    import zlib

    from polarbump_gl.formats.maps.png16 import _SIG, read_png16

    px = read_png16(source)
    h, w, c = px.shape
    raw = px.astype(">u2").view(np.uint8).reshape(h, w * c * 2).astype(np.int32)
    bpp, prev, body = 2 * c, np.zeros(raw.shape[1], np.int32), bytearray()
    for x in raw:
        a = np.concatenate([np.zeros(bpp, np.int32), x[:-bpp]])
        ul = np.concatenate([np.zeros(bpp, np.int32), prev[:-bpp]])
        est = a + prev - ul
        pa, pb, pc = np.abs(est - a), np.abs(est - prev), np.abs(est - ul)
        pred = np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, prev, ul))
        body += b"\x04" + ((x - pred) % 256).astype(np.uint8).tobytes()
        prev = x

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", w, h, 16, 2 if c == 3 else 6, 0, 0, 0)
    path.write_bytes(_SIG + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(body), 6)) + chunk(b"IEND", b""))


def _time(fn, arg, repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn(arg)
        ts.append(time.perf_counter() - t)
    return float(np.median(ts))


def cmd_compare(args) -> int:
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    out = {"obj": [], "png": [], "machine": _machine()}
    for size in args.sizes.split(","):
        path = make_meshes(work, SIZES[size], ["obj+vn"])["obj+vn"]
        readers = _obj_readers()
        times = {name: [] for name in readers}
        for _ in range(args.repeats):  # interleaved: each round runs every reader once
            for name, fn in readers.items():
                times[name].append(_time(fn, path, 1))
        mb = path.stat().st_size / 1e6
        for name, ts in times.items():
            out["obj"].append({"size": size, "reader": name, "s": float(np.median(ts)), "mb": mb})
    for label, path in _pngs(work):
        bits = 16 if "16-bit" in label else 8
        readers = _png_readers(bits)
        if "adaptive" in label and "4096" in label:
            readers = {k: v for k, v in readers.items() if "pure Python" not in k}  # minutes
        if "4096" in label:
            readers.pop("pypng (pure Python)", None)
        times = {name: [] for name in readers}
        for _ in range(args.repeats):
            for name, fn in readers.items():
                times[name].append(_time(fn, path, 1))
        for name, ts in times.items():
            out["png"].append({"map": label, "reader": name, "s": float(np.median(ts))})
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(out, indent=1))
    print(f"wrote {args.json}")
    return 0


# -- goals: whole processes beside a baseline ---------------------------------------------
def _wall(cmd: list[str], cwd: Path, timeout: float) -> float:
    t = time.perf_counter()
    try:
        r = subprocess.run(cmd, cwd=cwd, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return float("inf")
    took = time.perf_counter() - t
    return took if r.returncode == 0 else float("nan")


def cmd_goals(args) -> int:
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    here = Path(__file__).resolve().parents[3]
    base = Path(args.baseline).resolve()
    pythons = {"new": (here, sys.executable), "baseline": (base, str(base / ".venv" / "bin" / "python"))}
    obj = make_meshes(work, SIZES["1M"], ["obj+vn"])["obj+vn"]
    glb = make_meshes(work, SIZES["1M"], ["glb+n"])["glb+n"]
    outdir = Path(tempfile.mkdtemp(prefix="scaling_goals_"))
    jobs = {
        "default run (render.py: tbn, polar, diff at 800x600)": (
            ["render.py", "-o", str(outdir / "d.png")],
            args.repeats,
        ),
        "1M-triangle OBJ (vt + vn), tbn at 1920x1080": (
            ["render.py", "--mesh", str(obj), "--method", BASELINE, "--size", "1920x1080", "-o", str(outdir / "o.png")],
            args.big_repeats,
        ),
        "1M-triangle OBJ flat (vt + vn), no tangents, at 1920x1080": (
            ["render.py", "--mesh", str(obj), "--method", FLAT, "--size", "1920x1080", "-o", str(outdir / "f.png")],
            args.big_repeats,
        ),
        "1M-triangle GLB (NORMAL), tbn at 1920x1080": (
            ["render.py", "--mesh", str(glb), "--method", BASELINE, "--size", "1920x1080", "-o", str(outdir / "g.png")],
            args.big_repeats,
        ),
    }
    res = []
    for label, (cmd, repeats) in jobs.items():
        times = {k: [] for k in pythons}
        for _ in range(repeats):  # interleaved: baseline and new alternate
            for k, (cwd, py) in pythons.items():
                times[k].append(_wall([py, *cmd], cwd, args.timeout))
        res.append({"job": label, **{k: float(np.median(v)) for k, v in times.items()}, "runs": times})
        print(f"{label}: new {np.median(times['new']):.2f} s, baseline {np.median(times['baseline']):.2f} s")
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=base, capture_output=True, text=True)
    out = {"goals": res, "triangles_1M": 2 * (side_for(1e6) - 1) ** 2, "baseline_commit": head.stdout.strip()}
    Path(args.json).write_text(json.dumps(out, indent=1))
    print(f"wrote {args.json}")
    return 0


def cmd_report(args) -> int:
    data = {}
    for p in args.inputs:
        data.update(json.loads(Path(p).read_text()))
    write_report(data, Path(args.output))
    print(f"wrote {args.output}")
    return 0
