"""Hypothesis strategies for the fuzz suite: cases (files + argv) a new user could bring.

Each strategy starts from a valid input (a textured plane as OBJ/MTL, PLY, glTF and GLB, small
PNG/JPEG/TIFF maps, render options, batch lists) and mutates it: numbers replaced by nasty
ones, lines or keys dropped or duplicated, bytes flipped or cut, names too long or with odd
bytes, paths that are pipes, folders or the inputs themselves. Frames are 64x48.
"""

from __future__ import annotations

import io
import json
import struct
import zlib
from functools import cache

import numpy as np
from hypothesis import strategies as st
from PIL import Image

from tests.fuzz.contract import DIR, FIFO

SIZE = ["--size", "64x48"]
NASTY_NUMBERS = [
    "nan", "inf", "-inf", "1e39", "-1e39", "1e308", "1e-320", "0", "-0", "-1", "-2.5", "2147483648",
    "99999999999999999999", "4294967295", "", "x", "1e400", "0x10", "1,2", "--", "-", "1e200", "3.4e38",
]  # fmt: skip
LONG = "n" * 300
ODD = b"\xff\xfe"  # not UTF-8: a file name the locale cannot print


@cache
def base_files() -> dict:
    import tempfile
    from pathlib import Path

    from polarbump_gl.builtin.primitives import plane
    from polarbump_gl.formats.gltf.writer import write_glb
    from polarbump_gl.formats.obj.writer import write_obj

    mesh = plane(2.0, 2)
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        write_obj(t / "m.obj", [mesh], "m.mtl", "mat")
        out["m.obj"] = (t / "m.obj").read_bytes()
        png = _png(_normal_texels(8, 8))
        write_glb(t / "m.glb", [(mesh, 0)], [{"name": "mat", "normal_png": png, "base_color": (0.8, 0.7, 0.6)}])
        out["m.glb"] = (t / "m.glb").read_bytes()
    out["m.mtl"] = b"newmtl mat\nKd 0.8 0.8 0.8\nKs 0.2 0.2 0.2\nNs 32\nnorm n.png\nmap_Kd c.png\n"
    out["n.png"] = _png(_normal_texels(8, 8))
    out["c.png"] = _png((np.arange(8 * 8 * 3).reshape(8, 8, 3) * 5 % 256).astype(np.uint8))
    out["h.png"] = _png((np.arange(64).reshape(8, 8) * 4).astype(np.uint8))
    v = "\n".join(f"{x:g} {y:g} {z:g} 0 0 1 {u:g} {w:g}" for (x, y, z), (u, w) in zip(mesh.positions, mesh.uvs))
    f = "\n".join(f"3 {a} {b} {c}" for a, b, c in mesh.indices)
    out["m.ply"] = (
        f"ply\nformat ascii 1.0\nelement vertex {len(mesh.positions)}\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty float s\n"
        f"property float t\nelement face {len(mesh.indices)}\nproperty list uchar int vertex_indices\n"
        f"end_header\n{v}\n{f}\n"
    ).encode()
    return out


def _normal_texels(w, h):
    t = np.zeros((h, w, 3), np.uint8)
    t[...] = (128, 128, 255)
    t[:, ::2] = (160, 128, 240)
    return t


def _png(arr, mode=None) -> bytes:
    b = io.BytesIO()
    Image.fromarray(arr, mode).save(b, format="PNG")
    return b.getvalue()


def _gltf_doc() -> tuple[dict, bytes]:
    glb = base_files()["m.glb"]
    jlen = struct.unpack_from("<I", glb, 12)[0]
    doc = json.loads(glb[20 : 20 + jlen])
    blen = struct.unpack_from("<I", glb, 20 + jlen)[0]
    return doc, glb[28 + jlen : 28 + jlen + blen]


# -- generic mutations --------------------------------------------------------------------------
@st.composite
def mutated_text(draw, text: bytes) -> bytes:
    lines = text.split(b"\n")
    for _ in range(draw(st.integers(1, 4))):
        if not lines:
            lines = [b""]
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["del", "dup", "num", "ins", "trunc", "bytes", "spaces"]))
        if op == "del":
            del lines[i]
        elif op == "dup":
            lines.insert(i, lines[i])
        elif op == "num":
            toks = lines[i].split(b" ")
            j = draw(st.integers(0, len(toks) - 1))
            toks[j] = draw(st.sampled_from(NASTY_NUMBERS)).encode()
            lines[i] = b" ".join(toks)
        elif op == "ins":
            lines.insert(i, draw(st.sampled_from(INSERTS)))
        elif op == "trunc":
            lines = lines[:i]
        elif op == "bytes":
            lines[i] = lines[i] + draw(st.binary(max_size=12))
        else:
            lines[i] = lines[i].replace(b" ", b"  ")
    return b"\n".join(lines)


INSERTS = [
    b"f 1 2 3", b"f -1 -2 -3", b"f 1 1 1", b"f 999 1 2", b"f 0 1 2", b"v 1e39 0 0", b"v nan 0 0", b"vt 0.5",
    b"vn 0 0 0", b"usemtl nope", b"usemtl", b"mtllib nope.mtl", b"mtllib " + LONG.encode() + b".mtl",
    b"mtllib pipe.mtl", b"mtllib sub", b"o", b"g x", b"s 1", b"f 1/1/1 2/2/2 3/3/3 4/4/4", b"\x00\x01\x02",
    b"element face 0", b"element vertex 99999999", b"property list uchar int vertex_indices",
    b"newmtl", b"map_Kd " + LONG.encode() + b".png", b"map_Kd tex  two.png", b"map_Kd pipe.png",
    b"map_Kd sub", b"map_Bump -bm 1e39 h.png", b"map_Bump -bm nan h.png", b"map_Bump c.png",
    b"map_Bump -pb_kind normal n.png", b"map_Bump -pb_kind what h.png", b"norm /dev/zero", b"norm m.obj",
    b"map_Kd " + ODD + b".png", b"Kd 1e39 1 1", b"Ks nan", b"Ns 0", b"Ns -1", b"Kd", b"norm big.png",
    b"norm la.png", b"map_Kd la.png", b"map_Kd rgba.png", b"map_Kd p.png", b"norm g16.png",
]  # fmt: skip


@st.composite
def image_bytes(draw) -> bytes:
    w, h = draw(st.integers(1, 12)), draw(st.integers(1, 12))
    mode = draw(st.sampled_from(["L", "LA", "RGB", "RGBA", "P", "I;16", "F", "1"]))
    fmt = draw(st.sampled_from(["PNG", "PNG", "JPEG", "TIFF", "BMP"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.sampled_from(["normal", "random", "grey"]))
    rgb = _normal_texels(w, h) if kind == "normal" else rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    if kind == "grey":
        rgb[..., 1] = rgb[..., 2] = rgb[..., 0]
    img = Image.fromarray(rgb, "RGB")
    if mode == "I;16":
        img = Image.fromarray(rgb[..., 0].astype(np.uint16) * 257)
    else:
        img = img.convert(mode) if mode != "F" else img.convert("L").convert("F")
    if fmt == "JPEG" and img.mode not in ("L", "RGB"):
        img = img.convert("RGB")
    if fmt == "BMP" and img.mode in ("LA", "I", "I;16", "F", "RGBA"):
        img = img.convert("RGB")
    if fmt == "PNG" and img.mode == "F":
        img = img.convert("L")
    b = io.BytesIO()
    img.save(b, format=fmt)
    data = bytearray(b.getvalue())
    op = draw(st.sampled_from(["none", "none", "huge", "flip", "cut", "zero"]))
    if op == "huge" and data[:4] == b"\x89PNG":
        data[16:24] = struct.pack(">II", draw(st.sampled_from([65535, 30000, 0, 9000])), 65535)
        data[29:33] = struct.pack(">I", zlib.crc32(bytes(data[12:29])))
    elif op == "flip" and data:
        for _ in range(draw(st.integers(1, 6))):
            k = draw(st.integers(0, len(data) - 1))
            data[k] = draw(st.integers(0, 255))
    elif op == "cut":
        data = data[: draw(st.integers(0, len(data)))]
    elif op == "zero":
        data = bytearray()
    return bytes(data)


def _texture_files(draw) -> dict:
    files = {"pipe.png": FIFO, "pipe.mtl": FIFO, "sub": DIR, "tex  two.png": base_files()["c.png"]}
    for name in ("la.png", "rgba.png", "p.png", "big.png", "g16.png", ODD + b".png"):
        files[name] = draw(image_bytes())
    files["la.png"] = _png(np.full((4, 4, 2), 200, np.uint8), "LA")
    files["rgba.png"] = _png(np.full((4, 4, 4), 200, np.uint8), "RGBA")
    return files


# -- the case kinds ------------------------------------------------------------------------------
@st.composite
def obj_cases(draw) -> dict:
    b = base_files()
    files = {"m.obj": draw(mutated_text(b["m.obj"])), "m.mtl": draw(mutated_text(b["m.mtl"]))}
    files.update({k: b[k] for k in ("n.png", "c.png", "h.png")})
    files.update(_texture_files(draw))
    if draw(st.booleans()):
        files["n.png"] = draw(image_bytes())
    extra = draw(st.sampled_from([[], ["--normal-map", "c.png"], ["--bump-kind", "normal"], ["-o", "c.png"]]))
    return {"files": files, "argv": ["--mesh", "m.obj", *SIZE, *extra]}


@st.composite
def ply_cases(draw) -> dict:
    files = {"m.ply": draw(mutated_text(base_files()["m.ply"]))}
    if draw(st.booleans()):
        files["m.ply"] = files["m.ply"].replace(b"ascii", b"binary_little_endian")
    return {"files": files, "argv": ["--mesh", "m.ply", *SIZE, "--method", "tbn"]}


NASTY_JSON = [
    None, True, -1, 0, 1, 2**31, 2**64, 1.5, "x", "", [], {}, [0], {"a": 1}, "RAW:1e400", "RAW:NaN",
    "RAW:-1e400", "data:,", "data:application/octet-stream;base64,@@", "pipe.bin", "/dev/zero", "sub",
    "missing.png", LONG, "m.glb", 4294967295, 5126, "VEC3", "SCALAR",
]  # fmt: skip


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*prefix, i))


@st.composite
def gltf_cases(draw) -> dict:
    doc, binary = _gltf_doc()
    doc = json.loads(json.dumps(doc))
    paths = [p for p in _paths(doc) if p]
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(paths))
        parent = doc
        try:
            for k in path[:-1]:
                parent = parent[k]
            if draw(st.integers(0, 4)) == 0:
                del parent[path[-1]]
            else:
                parent[path[-1]] = draw(st.sampled_from(NASTY_JSON))
        except (KeyError, IndexError, TypeError):
            pass
    container = draw(st.sampled_from(["gltf-bin", "gltf-data", "glb", "deep", "bytes"]))
    files = {"pipe.bin": FIFO, "sub": DIR, "m.bin": binary}
    if container == "gltf-data":
        import base64

        for buf in doc.get("buffers", []) if isinstance(doc.get("buffers"), list) else []:
            if isinstance(buf, dict) and "uri" not in buf:
                buf["uri"] = "data:application/octet-stream;base64," + base64.b64encode(binary).decode()
    elif container == "gltf-bin":
        for buf in doc.get("buffers", []) if isinstance(doc.get("buffers"), list) else []:
            if isinstance(buf, dict) and "uri" not in buf:
                buf["uri"] = draw(st.sampled_from(["m.bin", "m.bin", "pipe.bin", "/dev/zero", "sub", "gone.bin"]))
    text = json.dumps(doc)
    for raw in ("1e400", "NaN", "-1e400"):
        text = text.replace(f'"RAW:{raw}"', raw)
    if container == "deep":
        depth = draw(st.sampled_from([70, 1000, 100000]))
        text = '{"asset": {"version": "2.0"}, "x": ' + "[" * depth + "]" * depth + "}"
    if container in ("glb", "bytes"):
        js = text.encode() + b" " * (-len(text.encode()) % 4)
        body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
        data = bytearray(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
        if container == "bytes":
            for _ in range(draw(st.integers(1, 8))):
                k = draw(st.integers(0, len(data) - 1))
                data[k] = draw(st.integers(0, 255))
            data = data[: draw(st.integers(0, len(data)))]
        files["m.glb"] = bytes(data)
        return {"files": files, "argv": ["--mesh", "m.glb", *SIZE]}
    files["m.gltf"] = text.encode()
    return {"files": files, "argv": ["--mesh", "m.gltf", *SIZE]}


@st.composite
def image_cases(draw) -> dict:
    b = base_files()
    files = {"m.obj": b["m.obj"], "m.mtl": b["m.mtl"], "n.png": b["n.png"], "c.png": b["c.png"], "i.img": None}
    files["i.img"] = draw(image_bytes())
    role = draw(st.sampled_from(["--normal-map", "--height-map", "map_Kd", "map_Bump", "heightmap"]))
    if role == "heightmap":
        strength = draw(st.sampled_from(["10", "1e200", "-1e200", "0", "nan", "inf", "1e308", "-3"]))
        return {"files": files, "argv": ["i.img", "o.png", "--strength", strength], "program": "heightmap"}
    if role.startswith("map_"):
        files["m.mtl"] = b"newmtl mat\n" + role.encode() + b" i.img\n"
        return {"files": files, "argv": ["--mesh", "m.obj", *SIZE]}
    return {"files": files, "argv": ["--mesh", "m.obj", *SIZE, role, "i.img"]}


VEC_OPTS = ["--eye", "--target", "--up", "--light-dir"]
NUM_OPTS = ["--fov", "--light-intensity", "--ambient", "--kd", "--ks", "--shininess", "--normal-scale"]
NUM_OPTS += ["--bump-strength"]


@st.composite
def vec_value(draw) -> str:
    if draw(st.integers(0, 3)):  # mostly three plain numbers, negative ones included
        nums = draw(st.lists(st.floats(-10, 10).map(lambda x: round(x, 3)), min_size=3, max_size=3))
    else:
        nums = draw(st.lists(st.one_of(st.floats(-10, 10), st.sampled_from(NASTY_NUMBERS)), min_size=1, max_size=4))
    return ",".join(n if isinstance(n, str) else f"{n:g}" for n in nums)


OUT_NAMES = [
    "o.png", "o", "o.v2", "dir", ".", "", "c.png/x.png", "new/sub/x.png", ".o.png.tmp.png", LONG + ".png",
    "c.png", "m.obj", "n.png", "pipe.png", "dir/", "x.npy", "o.PNG",
]  # fmt: skip


@st.composite
def option_cases(draw) -> dict:
    b = base_files()
    files = {"m.obj": b["m.obj"], "m.mtl": b["m.mtl"], "n.png": b["n.png"], "c.png": b["c.png"], "h.png": b["h.png"]}
    files.update({"dir": DIR, "pipe.png": FIFO})
    argv = draw(st.sampled_from([["--scene", "torus"], ["--mesh", "m.obj"], [], ["--scene", "nope"]]))
    argv = [*argv, *SIZE]
    for opt in draw(st.lists(st.sampled_from(VEC_OPTS + NUM_OPTS + ["--method", "-o", "--save-float"]), max_size=4)):
        if opt in VEC_OPTS:
            value = draw(vec_value())
            argv += [f"{opt}={value}"] if draw(st.booleans()) else [opt, value]
        elif opt in NUM_OPTS:
            value = draw(
                st.one_of(
                    st.floats(0.01, 10).map(lambda x: f"{x:.3g}"),
                    st.sampled_from(NASTY_NUMBERS),
                    st.floats(-1e3, 1e3).map(str),
                    st.floats(allow_nan=False).map(repr),
                )
            )
            argv += [opt, value]
        elif opt == "--method":
            argv += [opt, draw(st.sampled_from(["tbn", "polar", "all", "tbn,polar", "nope", "", ","]))]
        else:
            argv += [opt, draw(st.sampled_from(OUT_NAMES))]
    if draw(st.integers(0, 5)) == 0:
        argv += draw(st.sampled_from([["--turntable", "2"], ["--turntable", "0"], ["--turntable", "-1"]]))
    if draw(st.integers(0, 5)) == 0:
        argv += draw(st.sampled_from([["--background", "2,0,0"], ["--filter", "x"], ["--help"], ["--size", "0x1"]]))
    outputs = [a for a in argv if a in OUT_NAMES] + [a + ".png" for a in argv if a in OUT_NAMES]
    inputs = ["m.obj", "m.mtl", "n.png", "c.png"] if "m.obj" in argv else []
    return {"files": files, "argv": argv, "outputs": outputs, "inputs": inputs}


ITEM_KEYS = {
    "scene": st.sampled_from(["torus", "nope", 1, None]),
    "mesh": st.sampled_from(["m.obj", "nope.obj", "pipe.png", 3, "dir"]),
    "method": st.sampled_from(["tbn", "polar,tbn", "nope", ["tbn"]]),
    "size": st.sampled_from(["64x48", "64x48", "0x0", [64, 48], 64]),
    "eye": st.sampled_from([[-2, 1, 3], "-2,1,3", [0, 0, 0], [1, 2], "nan,0,0", [[1]], "x"]),
    "light-dir": st.sampled_from([[-1, 1, 1], "-1,1,1", [0, 0, 0], [1e39, 0, 0]]),
    "output": st.sampled_from(["a.png", "a", "sub/", ".", "", "c.png", "../escape.png", LONG]),
    "name": st.sampled_from(["n1", "", None, LONG, "a/b"]),
    "help": st.just(True),
    "turntable": st.sampled_from([1, 2, 0, -1, "x"]),
    "ks": st.sampled_from([0.5, 1e39, -1, "nan"]),
    "ambient": st.sampled_from([0.1, 1e200]),
    "normal-map": st.sampled_from(["n.png", "c.png", "gone.png"]),
    "save-float": st.sampled_from(["f.npy", "f", "dir"]),
}


@st.composite
def batch_cases(draw) -> dict:
    b = base_files()
    files = {"m.obj": b["m.obj"], "m.mtl": b["m.mtl"], "n.png": b["n.png"], "c.png": b["c.png"]}
    files.update({"dir": DIR, "pipe.png": FIFO, "pipe.json": FIFO})
    items = []
    for _ in range(draw(st.integers(0, 3))):
        keys = draw(st.lists(st.sampled_from(sorted(ITEM_KEYS)), max_size=4, unique=True))
        item = {k: draw(ITEM_KEYS[k]) for k in keys}
        item.setdefault("size", "64x48")
        items.append(item)
    shape = draw(st.sampled_from(["list", "list", "dict", "deep", "scalar", "fifo", "bad"]))
    doc = {"list": items, "dict": {"defaults": {"size": "64x48"}, "items": items}, "scalar": 3}.get(shape, items)
    text = json.dumps(doc)
    if shape == "deep":
        text = "[" * 100000 + "]" * 100000
    elif shape == "bad":
        text = text[: draw(st.integers(0, len(text)))]
    files["b.json"] = text.encode()
    path = "pipe.json" if shape == "fifo" else "b.json"
    return {"files": files, "argv": ["batch", path, "--out", "outdir"], "program": "batch"}


@cache
def grid_obj(n: int, normals: bool) -> bytes:
    """A valid wavy grid of about n vertices, with or without vn lines."""
    k = int(np.sqrt(n))
    u, v = (a.ravel() for a in np.meshgrid(np.linspace(0, 1, k), np.linspace(0, 1, k)))
    z = 0.1 * np.sin(6 * u)
    lines = [f"v {a:.5f} {b:.5f} {c:.5f}" for a, b, c in zip(u, v, z)]
    lines += [f"vt {a:.5f} {b:.5f}" for a, b in zip(u, v)]
    if normals:
        lines += ["vn 0 0 1"] * len(u)
    idx = np.arange(k * k).reshape(k, k)[:-1, :-1].ravel() + 1
    n_ = "/{0}" if normals else ""
    for a in idx:
        for tri in ((a, a + 1, a + k + 1), (a, a + k + 1, a + k)):
            lines.append("f " + " ".join(f"{i}/{i}" + n_.format(i) for i in tri))
    return ("\n".join(lines) + "\n").encode()


@st.composite
def large_cases(draw) -> dict:
    """Valid meshes of growing size: each must finish within the hang bound."""
    n = draw(st.sampled_from([2_500, 10_000, 40_000]))
    return {"files": {"g.obj": grid_obj(n, draw(st.booleans()))}, "argv": ["--mesh", "g.obj", *SIZE]}


@st.composite
def check_cases(draw) -> dict:
    """render.py check on what rendering takes: a hostile glTF/GLB, or a valid OBJ with a hostile
    --normal-map image, with or without --json and --images (exit 1 is a finding, as a linter's)."""
    if draw(st.booleans()):
        case = draw(gltf_cases())
        asset = case["argv"][1]
        files = case["files"]
        extra: list[str] = []
    else:
        b = base_files()
        files = {"m.obj": b["m.obj"], "m.mtl": b["m.mtl"], "n.png": b["n.png"], "c.png": b["c.png"]}
        files["i.img"] = draw(image_bytes())
        asset, extra = "m.obj", ["--normal-map", "i.img"]
        extra += draw(st.sampled_from([[], ["--normal-y", "down"]]))
    extra += draw(st.sampled_from([[], ["--json", "r.json"], ["--images", "pics"], ["--json", "pics"]]))
    return {"files": files, "argv": ["check", asset, *extra], "program": "check"}


ALL = {
    "obj": obj_cases(),
    "ply": ply_cases(),
    "gltf": gltf_cases(),
    "image": image_cases(),
    "options": option_cases(),
    "batch": batch_cases(),
    "check": check_cases(),
}
# the GL limits, memory budget, output folder and JSON schema kinds, kept in their own module
from tests.fuzz import limits  # noqa: E402 - registered after the base kinds

ALL.update(limits.KINDS)
# numbers at the float32 limits in every place one enters, and writes under RLIMIT_FSIZE
from tests.fuzz import extremes  # noqa: E402 - registered after the base kinds

ALL.update(extremes.KINDS)
# In the long run only, a few cases each (a 40,000-vertex mesh takes seconds to load)
LARGE = {"large": large_cases()}
