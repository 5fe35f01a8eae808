"""Hard case 11: Adversarial input."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.lab.hard_cases.case import Case
from polarbump_gl.resources import CHECKOUT_DIR


def _glb(positions, normals, uvs, indices) -> bytes:
    """A minimal GLB (one primitive) from float32 arrays, for the adversarial-input case."""
    import struct

    chunks = [np.asarray(a, np.float32).tobytes() for a in (positions, normals, uvs)]
    chunks.append(np.asarray(indices, np.uint32).tobytes())
    offsets = np.cumsum([0] + [len(c) for c in chunks[:-1]]).tolist()
    n = len(positions)
    kinds = [("VEC3", 5126, n), ("VEC3", 5126, n), ("VEC2", 5126, n), ("SCALAR", 5125, int(np.size(indices)))]
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3}]}],
        "buffers": [{"byteLength": sum(len(c) for c in chunks)}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": len(c)} for o, c in zip(offsets, chunks)],
        "accessors": [
            {"bufferView": i, "componentType": ct, "count": cnt, "type": t} for i, (t, ct, cnt) in enumerate(kinds)
        ],
    }
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary = b"".join(chunks)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


_OBJ = "v 0 0 0\nv {x} 0 0\nv 0 1 0\nvt 0 0\nvt {u} 0\nvt 0 1\nvn 0 {ny} 1\nvn 0 0 1\nvn 0 0 1\nf 1/1/1 2/2/2 {k}/{k}/{k}\n"


_PLY = (
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0 0 0 1 0 0\n{x} 0 0 0 {ny} 1 {u} 0\n0 1 0 0 0 1 0 1\n3 0 1 {k}\n"
)


def adversarial_files(folder: Path) -> dict[str, Path]:
    """name -> a small mesh file with one bad value (and one good file per format)."""
    folder = Path(folder)
    files = {}
    good = {"x": 1, "u": 1, "ny": 0}
    variants = {
        "good": {},
        "NaN position": {"x": "nan"},
        "Inf position": {"x": "inf"},
        "NaN normal": {"ny": "nan"},
        "Inf normal": {"ny": "-inf"},
        "NaN UV": {"u": "nan"},
        "Inf UV": {"u": "inf"},
        "index past the end": {"k": 9},
        "negative index": {"k": -9},
    }
    for label, change in variants.items():
        vals = {**good, "k": 3, **change}
        files[f"OBJ {label}"] = folder / f"{label.replace(' ', '_')}.obj"
        files[f"OBJ {label}"].write_text(_OBJ.format(**vals))
        ply = dict(vals, k={3: 2, 9: 7, -9: -1}[vals["k"]])  # PLY is 0-based and has no relative indices
        files[f"PLY {label}"] = folder / f"{label.replace(' ', '_')}.ply"
        files[f"PLY {label}"].write_text(_PLY.format(**ply))
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    nrm, uv = np.tile([0.0, 0.0, 1.0], (3, 1)), np.array([[0, 0], [1, 0], [0, 1]], float)
    for label, (p, n, t, i) in {
        "good": (pos, nrm, uv, [0, 1, 2]),
        "NaN position": (np.where([[0], [1], [0]], np.nan, pos), nrm, uv, [0, 1, 2]),
        "Inf normal": (pos, np.where([[0], [1], [0]], np.inf, nrm), uv, [0, 1, 2]),
        "NaN UV": (pos, nrm, np.where([[0], [1], [0]], np.nan, uv), [0, 1, 2]),
        "index past the end": (pos, nrm, uv, [0, 1, 7]),
    }.items():
        files[f"GLB {label}"] = folder / f"{label.replace(' ', '_')}.glb"
        files[f"GLB {label}"].write_bytes(_glb(p, n, t, i))
    return files


def case11_adversarial(renderer=None, cli: bool = True) -> dict:
    """NaN / Inf in positions, normals, UVs and out-of-range indices: rejected on load."""
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        files = adversarial_files(Path(tmp))
        for label, path in files.items():
            try:
                scene_from_file(path)
                out[label] = "loaded"
            except InputError as err:
                out[label] = err.problem
        if cli:  # the user's view: one line on stderr, exit status 2, no traceback
            root = CHECKOUT_DIR
            res = subprocess.run(
                [
                    sys.executable,
                    str(root / "render.py"),
                    "--mesh",
                    str(files["OBJ NaN UV"]),
                    "-o",
                    str(Path(tmp) / "x.png"),
                ],
                capture_output=True,
                text=True,
                cwd=root,
            )
            out["cli"] = {"returncode": res.returncode, "stderr": res.stderr.strip()}
    return out


def _summary_11(r):
    bad = {k: v for k, v in r.items() if k != "cli" and "good" not in k}
    rejected = sum(v != "loaded" for v in bad.values())
    return (
        f'{rejected} of {len(bad)} bad OBJ/PLY/GLB files rejected on load, e.g. "{r["OBJ NaN UV"]}", '
        f'"{r["PLY negative index"]}"; render.py exits {r.get("cli", {}).get("returncode", "-")} with one line'
    )


CASE = Case(
    key="11",
    title="Adversarial input",
    naive=(
        "NaN/Inf reach the GPU as black or NaN pixels; bad indices crash or wrap "
        "(trimesh wraps a negative PLY index Python-style)"
    ),
    ours=(
        "Mesh validates on construction; loader checks PLY's raw "
        "face indices and words trimesh's IndexError; glTF reader checks its accessors. InputError -> one line, exit 2"
    ),
    measure=case11_adversarial,
    summary=_summary_11,
)
