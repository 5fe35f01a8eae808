"""Fuzz kinds for numbers at the float32 limits, in every place a number enters: CLI options, batch
keys, glTF node transforms, accessor min/max, vertex coordinates and material factors, and meshes
whose extents are 1e-30 or 1e30, or degenerate in one axis or all three; and writes under a small
RLIMIT_FSIZE. Registered into strategies.ALL at its end (tests/test_fuzz.py and the long run,
`python -m tests.fuzz 20000`, include them). The contract (tests/fuzz/contract.py): each renders,
or is one line naming the value and why, with exit 2.
"""

from __future__ import annotations

import json
import struct

import numpy as np
from hypothesis import strategies as st

SIZE = ["--size", "64x48"]


def base_files() -> dict:
    # strategies.py imports this module to register its kinds: its helpers are looked up when drawn
    from tests.fuzz import strategies

    return strategies.base_files()


def _gltf_doc() -> tuple[dict, bytes]:
    from tests.fuzz import strategies

    return strategies._gltf_doc()


# the float32 limits and what lies just past them, zero where a length is meant, float64 subnormals
EXTREME = [
    3.4e38, -3.4e38, 3.4028235e38, 1e38, -1e38, 1e-38, -1e-38, 1.17549435e-38, 1.4e-45, -1.4e-45, 1e-45,
    5e-324, 2.2250738585072014e-308, 1e-30, 1e30, 1e18, 1e19, 1e20, 0.0, -0.0, 1.0,
]  # fmt: skip
EXTREME_TEXT = [repr(x) for x in EXTREME] + ["3.5e38", "-3.5e38", "1e-46", "0e0"]


def _num(draw) -> float:
    return draw(st.sampled_from(EXTREME))


def _vec(draw, n: int) -> list[float]:
    base = list(draw(st.sampled_from([[0.0] * n, [1.0] * n, ([2.0, 1.0, 3.0, 1.0] * 4)[:n]])))
    for i in draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True)):
        base[i] = _num(draw)
    return base


# -- CLI options ---------------------------------------------------------------------------------------
VEC_OPTS = ["--eye", "--target", "--up", "--light-dir", "--background"]
NUM_OPTS = ["--fov", "--light-intensity", "--ambient", "--kd", "--ks", "--shininess", "--normal-scale"]
NUM_OPTS += ["--bump-strength"]


@st.composite
def extreme_option_cases(draw) -> dict:
    b = base_files()
    files = {k: b[k] for k in ("m.obj", "m.mtl", "n.png", "c.png", "h.png")}
    scene = draw(st.sampled_from([["--scene", "torus"], ["--scene", "plane"], ["--mesh", "m.obj"]]))
    argv = [*scene, *SIZE, "--method", draw(st.sampled_from(["tbn", "polar", "tbn-deriv", "polar-world"]))]
    for opt in draw(st.lists(st.sampled_from(VEC_OPTS + NUM_OPTS), min_size=1, max_size=3, unique=True)):
        if opt in VEC_OPTS:
            value = ",".join(draw(st.sampled_from(EXTREME_TEXT)) if draw(st.booleans()) else "1" for _ in range(3))
            argv += [f"{opt}={value}"]
        else:
            argv += [f"{opt}={draw(st.sampled_from(EXTREME_TEXT))}"]
    if draw(st.integers(0, 3)) == 0:
        argv += ["--height-map", "h.png", "--bump-strength", draw(st.sampled_from(EXTREME_TEXT))]
    return {"files": files, "argv": [*argv, "-o", "o.png"], "outputs": ["o.png"], "inputs": list(files)}


# -- batch keys ----------------------------------------------------------------------------------------
BATCH_VEC = ["eye", "target", "up", "light-dir"]
BATCH_NUM = ["fov", "ks", "kd", "ambient", "light-intensity", "shininess", "normal-scale"]


@st.composite
def extreme_batch_cases(draw) -> dict:
    b = base_files()
    files = {k: b[k] for k in ("m.obj", "m.mtl", "n.png", "c.png")}
    files["tiny.obj"] = scaled_obj((1e-30, 1e-30, 1e-30), (0.0, 0.0, 0.0))
    items = []
    for _ in range(draw(st.integers(1, 3))):
        item: dict = {"size": "32x24"}
        item.update(draw(st.sampled_from([{"scene": "torus"}, {"mesh": "m.obj"}, {"mesh": "tiny.obj"}])))
        for key in draw(st.lists(st.sampled_from(BATCH_VEC + BATCH_NUM), max_size=3, unique=True)):
            item[key] = _vec(draw, 3) if key in BATCH_VEC else _num(draw)
        items.append(item)
    text = json.dumps(items)  # repr keeps every digit: 5e-324 stays a subnormal
    return {"files": files, "argv": ["batch", "b.json", "--out", "outdir"], "program": "batch", "b.json": text}


def _with_list(case: dict) -> dict:
    case["files"]["b.json"] = case.pop("b.json").encode()
    case["inputs"] = list(case["files"])
    return case


# -- meshes: vertex coordinates and extents ------------------------------------------------------------------
def scaled_obj(scale, offset) -> bytes:
    """A 4x4 wavy grid with UVs (extent 1 in x and y, 0.2 in z), scaled per axis and moved."""
    k = 4
    u, v = (a.ravel() for a in np.meshgrid(np.linspace(0, 1, k), np.linspace(0, 1, k)))
    p = np.stack([u, v, 0.1 * np.sin(6 * u)], axis=1) * np.asarray(scale) + np.asarray(offset)
    lines = ["mtllib m.mtl", "usemtl mat"] + [f"v {float(a)!r} {float(b)!r} {float(c)!r}" for a, b, c in p]
    lines += [f"vt {a:.3f} {b:.3f}" for a, b in zip(u, v)]
    idx = np.arange(k * k).reshape(k, k)[:-1, :-1].ravel() + 1
    for a in idx:
        for tri in ((a, a + 1, a + k + 1), (a, a + k + 1, a + k)):
            lines.append("f " + " ".join(f"{i}/{i}" for i in tri))
    return ("\n".join(lines) + "\n").encode()


EXTENTS = [1e-30, 1e30, 1e-38, 1e-45, 5e-324, 3.4e38, 1e18, 1e-12, 1.0, 0.0]


@st.composite
def extreme_mesh_cases(draw) -> dict:
    """Extents 1e-30 .. 1e30 and past float32, degenerate in one axis or all three, moved by extremes."""
    s = draw(st.sampled_from(EXTENTS))
    shape = draw(st.sampled_from(["all", "all", "flat-x", "flat-z", "point", "mixed"]))
    scale = {"all": (s, s, s), "flat-x": (0.0, s, s), "flat-z": (s, s, 0.0), "point": (0.0, 0.0, 0.0)}.get(
        shape, (s, draw(st.sampled_from(EXTENTS)), s)
    )
    offset = draw(st.sampled_from([(0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 2.0, 3.0), (1e18, 0.0, 0.0), (1e-30,) * 3]))
    b = base_files()
    files = {"g.obj": scaled_obj(scale, offset), "m.mtl": b["m.mtl"], "n.png": b["n.png"], "c.png": b["c.png"]}
    if draw(st.booleans()):  # the MTL's material factors at the limits too
        x = [draw(st.sampled_from(EXTREME_TEXT)) for _ in range(4)]
        files["m.mtl"] = (
            f"newmtl mat\nKd {x[0]} {x[0]} 1\nKs {x[1]} 0.2 0.2\nNs {x[2]}\nnorm n.png\nmap_Kd c.png\n"
            f"map_Bump -bm {x[3]} n.png\n"
        ).encode()
    method = draw(st.sampled_from(["tbn", "polar", "tbn-deriv", "polar-vertex", "tbn-world"]))
    argv = ["--mesh", "g.obj", *SIZE, "--method", method, "-o", "o.png"]
    if draw(st.integers(0, 3)) == 0:  # an eye given beside the mesh: its depth range must hold too
        argv += ["--eye=" + ",".join(repr(x) for x in _vec(draw, 3))]
    return {"files": files, "argv": argv, "outputs": ["o.png"], "inputs": list(files)}


# -- glTF: node transforms, accessor min/max, vertex data, material factors ------------------------------------
@st.composite
def extreme_gltf_cases(draw) -> dict:
    doc, binary = _gltf_doc()
    doc = json.loads(json.dumps(doc))
    binary = bytearray(binary)
    for place in draw(st.lists(st.sampled_from(["node", "parent", "minmax", "vertex", "material"]), min_size=1)):
        if place == "node":
            node = doc["nodes"][0]
            key = draw(st.sampled_from(["translation", "scale", "rotation", "matrix"]))
            node[key] = _vec(draw, {"translation": 3, "scale": 3, "rotation": 4, "matrix": 16}[key])
            if key == "matrix":
                node["matrix"] = [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0]
                for i in draw(st.lists(st.integers(0, 15), min_size=1, max_size=4)):
                    node["matrix"][i] = _num(draw)
        elif place == "parent":  # a parent scaling by 1000 (or an extreme) above the mesh's node
            if len(doc["nodes"]) == 1:
                doc["nodes"].append({"children": [0], "scale": [1000.0] * 3})
                doc["scenes"][0]["nodes"] = [1]
            doc["nodes"][1]["scale"] = [draw(st.sampled_from([1000.0, *EXTREME]))] * 3
        elif place == "minmax":
            acc = doc["accessors"][0]
            acc[draw(st.sampled_from(["min", "max"]))] = _vec(draw, 3)
        elif place == "vertex":  # POSITION floats in the buffer, at bufferView 1
            view = doc["bufferViews"][1]
            factor = draw(st.sampled_from(EXTENTS))
            pos = np.frombuffer(bytes(binary[view["byteOffset"] : view["byteOffset"] + 108]), "<f4").reshape(9, 3)
            with np.errstate(over="ignore", under="ignore", invalid="ignore"):
                new = (pos.astype(np.float64) * factor).astype("<f4")
            if draw(st.booleans()):
                new[draw(st.integers(0, 8)), draw(st.integers(0, 2))] = np.float32(_num(draw))
            binary[view["byteOffset"] : view["byteOffset"] + 108] = new.tobytes()
        else:
            mat = doc["materials"][0]
            which = draw(st.sampled_from(["base", "metallic", "roughness", "normal", "cutoff", "emissive"]))
            if which == "base":
                mat["pbrMetallicRoughness"]["baseColorFactor"] = _vec(draw, 4)
            elif which == "metallic":
                mat["pbrMetallicRoughness"]["metallicFactor"] = _num(draw)
            elif which == "roughness":
                mat["pbrMetallicRoughness"]["roughnessFactor"] = _num(draw)
            elif which == "normal":
                mat["normalTexture"]["scale"] = _num(draw)
            elif which == "cutoff":
                mat["alphaMode"], mat["alphaCutoff"] = "MASK", _num(draw)
            else:
                mat["emissiveFactor"] = _vec(draw, 3)
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + bytes(binary)
    glb = struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body
    argv = ["--mesh", "m.glb", *SIZE, "--method", draw(st.sampled_from(["tbn", "polar"])), "-o", "o.png"]
    return {"files": {"m.glb": glb}, "argv": argv, "outputs": ["o.png"], "inputs": ["m.glb"]}


# -- the file-size limit -------------------------------------------------------------------------------------
@st.composite
def file_size_cases(draw) -> dict:
    """Every command that writes, under RLIMIT_FSIZE (run_case sets it around the run): one line,
    exit 2 (a batch: exit 1 with its items failed), no temporary file left, no input touched."""
    b = base_files()
    files = {k: b[k] for k in ("m.obj", "m.mtl", "n.png", "c.png")}
    limit = draw(st.one_of(st.sampled_from([0, 1, 100, 1000, 4096, 20000, 1 << 20]), st.integers(0, 60000)))
    what = draw(st.sampled_from(["render", "render-all", "float", "batch", "turntable", "heightmap"]))
    size = draw(st.sampled_from(["64x48", "160x120"]))
    if what == "heightmap":
        case = {"files": files, "argv": ["n.png", "hn.png"], "program": "heightmap"}
    elif what == "batch":
        files["b.json"] = json.dumps([{"scene": "torus", "size": size}, {"mesh": "m.obj", "size": size}]).encode()
        case = {"files": files, "argv": ["batch", "b.json", "--out", "outdir"], "program": "batch"}
    else:
        argv = ["--mesh", "m.obj", "--size", size, "-o", "o.png"]
        argv += {
            "render": ["--method", "tbn"],
            "render-all": ["--method", "tbn,polar"],
            "float": ["--save-float", "f"],
        }.get(what, ["--turntable", "2"])
        case = {"files": files, "argv": argv}
    case.update(fsize=limit, inputs=list(files))
    return case


KINDS = {
    "x_options": extreme_option_cases(),
    "x_batch": extreme_batch_cases().map(_with_list),
    "x_mesh": extreme_mesh_cases(),
    "x_gltf": extreme_gltf_cases(),
    "fsize": file_size_cases(),
}
QUICK = {"x_options": 25, "x_batch": 10, "x_mesh": 30, "x_gltf": 30, "fsize": 12}  # tests/test_fuzz.py's default
