"""Fuzz kinds for the GL context's limits, the memory budget, every subcommand's output folder
and the JSON schemas (bench results, preview scripts); registered into strategies.ALL at its
end, so tests/test_fuzz.py and the long run (`python -m tests.fuzz 10000`) include them."""

from __future__ import annotations

import json
import struct
import zlib
from functools import cache

import numpy as np
from hypothesis import strategies as st

from tests.fuzz.contract import DIR, FIFO

SMALL = ["--size", "64x48"]
# over a GL limit (llvmpipe: 16384 per side, 1 GiB a texture) or the option's, so nothing big is drawn
OVER_SIZES = ["16384x8192", "16384x16384", "16385x64", "64x16385", "99999x1", "0x0", "1x0"]
BUDGETS = ["1K", "300K", "2M", "64M", "0.000001", "0", "-1", "1e3", "lots", "", " 64M ", "1.5GiB", "0.5", "3T"]
SMALL_BUDGETS = ["1K", "300K", "2M", "64M", "0.000001", "0", "-1", "lots"]  # never a big decode


def _chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))


@cache
def ramp_png(w: int, h: int, bits: int, channels: int, lie: tuple | None = None) -> bytes:
    """A height ramp PNG streamed row by row into zlib (rows after the first are filter Up of
    zeros), so 16000x3000 is ~300 kB; `lie`: the header states this (w, h) instead."""
    top = (1 << bits) - 1
    ramp = np.rint(np.arange(w) * top / max(w - 1, 1)).astype(">u2" if bits == 16 else np.uint8)
    first = b"\x00" + np.repeat(ramp, channels).tobytes()
    z = zlib.compressobj(6)
    idat = z.compress(first) + b"".join(z.compress(b"\x02" + bytes(len(first) - 1)) for _ in range(h - 1)) + z.flush()
    hw, hh = lie or (w, h)
    ctype = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    ihdr = struct.pack(">IIBBBBB", hw, hh, bits, ctype, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", idat) + _chunk(b"IEND", b"")


@cache
def plane_files() -> dict:
    import tempfile
    from pathlib import Path

    from polarbump_gl.builtin.primitives import plane
    from polarbump_gl.formats.obj.writer import write_obj

    with tempfile.TemporaryDirectory() as tmp:
        write_obj(Path(tmp) / "m.obj", [plane(2.0, 2)], "m.mtl", "mat")
        return {"m.obj": (Path(tmp) / "m.obj").read_bytes()}


# -- GL limits -------------------------------------------------------------------------------------
@st.composite
def gl_limit_cases(draw) -> dict:
    """--size over a limit, in every command that renders, and maps at the texture limit's edge."""
    files = dict(plane_files())
    side = draw(st.sampled_from([(16384, 1), (16385, 1), (1, 16385), (8, 8), (16384, 2)]))
    if draw(st.booleans()):  # a map at the texture limit's edge, either side of it
        side = draw(st.sampled_from([(st.integers(16000, 16400), 1), (1, st.integers(16000, 16400))]))
        side = tuple(draw(s) if not isinstance(s, int) else s for s in side)
    files["n.png"] = ramp_png(*side, 8, 3)
    files["m.mtl"] = b"newmtl mat\nKd 0.8 0.8 0.8\n" + draw(st.sampled_from([b"norm n.png\n", b"map_Bump n.png\n"]))
    size = draw(st.sampled_from(OVER_SIZES + ["64x48"]))
    if draw(st.booleans()):  # 2 GiB and more as float RGBA, within 16384 a side: over llvmpipe's byte limit
        a, b = 16384, draw(st.integers(8192, 16384))
        size = f"{a}x{b}" if draw(st.booleans()) else f"{b}x{a}"
    elif draw(st.integers(0, 3)) == 0:  # small frames that render
        size = f"{draw(st.integers(1, 96))}x{draw(st.integers(1, 96))}"
    where = draw(st.sampled_from(["render", "render", "compare", "batch", "mesh"]))
    if where == "compare":
        return {"files": files, "argv": ["compare", "--method", "tbn", "--size", size, "-o", "cmp"]}
    if where == "batch":
        files["b.json"] = json.dumps([{"scene": "plane", "size": size}, {"mesh": "m.obj", "size": "64x48"}]).encode()
        return {"files": files, "argv": ["batch", "b.json", "--out", "o"], "program": "batch"}
    mesh = ["--mesh", "m.obj"] if where == "mesh" else ["--scene", draw(st.sampled_from(["plane", "torus"]))]
    return {"files": files, "argv": [*mesh, "--method", "tbn", "--size", size, "-o", "o.png"]}


# -- the memory budget -----------------------------------------------------------------------------
@st.composite
def memory_cases(draw) -> dict:
    """POLARBUMP_MEMORY_BUDGET values against maps of every stage: a map_Bump height map (16 or
    8 bits, up to issue 20's 16000x3000), a normal map, the heightmap command, headers that lie."""
    kind = draw(st.sampled_from(["small", "small", "huge", "lie"]))
    if kind == "huge":
        w, h, bits, lie = 16000, 3000, 16, None
    elif kind == "lie":
        w, h, bits = 64, 48, draw(st.sampled_from([8, 16]))
        lie = draw(st.sampled_from([(16000, 3000), (8192, 8192), (9000, 9000), (1, 1)]))
    else:
        w, h = draw(st.sampled_from([(64, 48), (300, 200), (1, 1), (1000, 500)]))
        bits, lie = draw(st.sampled_from([8, 16])), None
    channels = draw(st.sampled_from([1, 3, 4]))
    budget = draw(st.sampled_from(SMALL_BUDGETS if kind == "huge" or (w * h > 100_000) else BUDGETS))
    files = dict(plane_files())
    files["h.png"] = ramp_png(w, h, bits, channels, lie)
    env = {"POLARBUMP_MEMORY_BUDGET": budget}
    how = draw(st.sampled_from(["map_Bump", "norm", "heightmap", "normal-map"]))
    if how == "heightmap":
        out = draw(st.sampled_from(["n.png", "sub/n.png"]))
        return {"files": files, "argv": ["h.png", out], "program": "heightmap", "env": env, "outputs": [out]}
    files["m.mtl"] = b"newmtl mat\n" + {"map_Bump": b"map_Bump h.png\n", "norm": b"norm h.png\n"}.get(how, b"")
    argv = ["--mesh", "m.obj", *SMALL, "--method", "tbn", "-o", "o.png"]
    if how == "normal-map":
        argv += ["--normal-map", "h.png"]
    return {"files": files, "argv": argv, "env": env}


# -- output folders and the JSON schemas ------------------------------------------------------------
def bench_result() -> dict:
    """The smallest result --from-json takes: two scenes' worth of tbn, polar and fetch rows."""
    row = {
        "time": {"median_ms": 2.0, "min_ms": 1.5, "max_ms": 3.0, "frames": 3, "mpix_s": 1.0, "ratio_tbn": 1.0,
                 "ratio_fetch": 1.2, "paired_ratio_tbn": 1.0, "rounds_faster_than_tbn": 0},
        "method": {"max": 0.5, "p99": 0.1, "mean": 0.01, "over1_pct": 0.0, "angle_max": 0.01, "angle_p99": 0.0},
        "impl": None, "verified": True, "note": "",
    }  # fmt: skip
    methods = ("tbn", "polar", "fetch")
    machine = {
        "cpu": "cpu", "cores": 2, "threads": 2, "lp_num_threads": None, "gl_renderer": "llvmpipe",
        "gl_version": "4.5", "python": "3", "numpy": "2", "moderngl": "5", "platform": "linux",
    }  # fmt: skip
    return {
        "meta": {
            "machine": machine,
            "config": {"size": [64, 48], "frames": 3, "warmup": 1, "filter": "trilinear", "quick": True},
            "peer": None,
            "peer_unavailable": "not requested",
            "wall_s": 1.0,
        },
        "methods": {m: {"bytes_per_vertex": 32, "ops": None} for m in methods},
        "scenes": {
            s: {"triangles": 2, "vertices": 4, "covered_pixels": 100, "results": {m: row for m in methods}}
            for s in ("default", "torus")
        },  # fmt: skip
        "opcost": None,
        "gpu": {"unavailable": "no timer queries"},
    }


NASTY = [None, True, -1, 0, 1.5, "x", "", [], {}, [0], {"a": 1}, 1e300, 2**64]


def _mutate(draw, doc):
    paths, stack = [], [((), doc)]
    while stack:
        path, node = stack.pop()
        if path:
            paths.append(path)
        items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
        stack += [((*path, k), v) for k, v in items]
    for _ in range(draw(st.integers(0, 3))):
        path = draw(st.sampled_from(paths))
        parent = doc
        try:
            for k in path[:-1]:
                parent = parent[k]
            if draw(st.integers(0, 3)) == 0:
                del parent[path[-1]]
            else:
                parent[path[-1]] = draw(st.sampled_from(NASTY))
        except (KeyError, IndexError, TypeError):
            pass
    return doc


FOLDERS = ["afile", "afile/sub", "pipe", "dir", "new/deeper", "n" * 300, "m.obj", ""]
SCRIPT_EVENTS = [
    {"frame": 0, "key": "2"}, {"t": 0.1, "drag": [5, 5]}, {"frame": 1, "scroll": 1}, {"frame": 0, "resize": [64, 48]},
    {"frame": 0, "screenshot": "s.png"}, {"frame": 0, "drag": [1, 2], "from": [3, 4], "button": "right"},
]  # fmt: skip


@st.composite
def output_json_cases(draw) -> dict:
    """Each subcommand's output folder against a file, a pipe, a long name; bench results and
    preview scripts mutated (a key dropped, a dict where a scalar belongs)."""
    files = {**plane_files(), "m.mtl": b"newmtl mat\n", "afile": b"mine", "pipe": FIFO, "dir": DIR}
    folder = draw(st.sampled_from(FOLDERS))
    cmd = draw(st.sampled_from(["bench", "bench", "preview", "compare", "batch", "validate"]))
    if cmd == "bench":
        doc = _mutate(draw, json.loads(json.dumps(bench_result())))
        files["r.json"] = json.dumps(doc).encode()
        argv = ["bench", "--from-json", "r.json", "--out", folder, *draw(st.sampled_from([[], ["--docs"]]))]
        return {"files": files, "argv": argv, "program": "bench", "inputs": ["r.json", "afile", "m.obj"]}
    if cmd == "preview":
        events = [
            _mutate(draw, json.loads(json.dumps(e))) for e in draw(st.lists(st.sampled_from(SCRIPT_EVENTS), max_size=3))
        ]
        files["s.json"] = json.dumps(events).encode()
        return {"files": files, "argv": ["preview", "--script", "s.json", "--frames", "2", "--shots", folder]}
    if cmd == "compare":
        return {"files": files, "argv": ["compare", "--scene", "plane", "--size", "32x24", "-o", folder]}
    if cmd == "validate":
        return {"files": files, "argv": ["validate", "--method", "tbn", "--size", "32x24", "--images", folder]}
    files["b.json"] = json.dumps([{"scene": "plane", "size": "32x24", "method": "tbn"}]).encode()
    return {"files": files, "argv": ["batch", "b.json", "--out", folder], "program": "batch", "inputs": ["b.json"]}


KINDS = {"gl_limits": gl_limit_cases(), "memory": memory_cases(), "out_json": output_json_cases()}
QUICK = {"gl_limits": 12, "memory": 20, "out_json": 25}  # tests/test_fuzz.py's default run
