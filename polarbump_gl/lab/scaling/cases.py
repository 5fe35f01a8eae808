"""The inputs of the scaling table and the measurement of one case, run in a child process
(python -m polarbump_gl.lab.scaling.cases CASE.json) so that each case's peak memory is its own.

Meshes are wavy height-field grids (every vertex normal distinct, as on a scan) written as OBJ
(with `vt` and `vn`, or `vt` only) and GLB (NORMAL, NORMAL + TANGENT, or neither: flat); maps
are 8-bit RGB normal-map PNGs (and one 16-bit one) of a few bump frequencies.
"""

from __future__ import annotations

import json
import resource
import struct
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl.builtin.scenes import bump_map
from polarbump_gl.formats.loader import load_mesh_file
from polarbump_gl.formats.maps.decode import decode_normal_map, load_image
from polarbump_gl.formats.maps.png16 import write_png16
from polarbump_gl.geometry.tangents import compute_tangents, tangents_for
from polarbump_gl.gl.mipmaps import build_float_mipmaps
from polarbump_gl.gl.renderer import Renderer, upload_texture
from polarbump_gl.gl.variant import interleaved, vertex_layout
from polarbump_gl.lab.method_roles import BASELINE
from polarbump_gl.methods.registry import get_method
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh, angle_weighted_normals
from polarbump_gl.scene.scene import Scene

GLB_JSON, GLB_BIN = 0x4E4F534A, 0x004E4942


def grid(n: int):
    """(positions, normals, uvs, indices) of an n x n vertex grid: 2 (n - 1)^2 triangles."""
    x, y = np.meshgrid(np.linspace(-1.0, 1.0, n), np.linspace(-1.0, 1.0, n))
    a, k = 0.04, 6.0
    z = a * np.sin(k * x) * np.cos(k * y)
    dzdx = a * k * np.cos(k * x) * np.cos(k * y)
    dzdy = -a * k * np.sin(k * x) * np.sin(k * y)
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    nrm = np.column_stack([-dzdx.ravel(), -dzdy.ravel(), np.ones(n * n)])
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    uv = np.column_stack([(x.ravel() + 1) * 2.0, (y.ravel() + 1) * 2.0])  # 4 tiles across
    i = np.arange(n * n).reshape(n, n)
    q = [i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, 1:].ravel(), i[1:, :-1].ravel()]
    idx = np.concatenate([np.column_stack([q[0], q[1], q[2]]), np.column_stack([q[0], q[2], q[3]])])
    return pos, nrm, uv, idx


def side_for(triangles: int) -> int:
    return int(round(np.sqrt(triangles / 2.0))) + 1


def write_obj(path: Path, pos, nrm, uv, idx, with_normals: bool) -> None:
    f = idx + 1
    with open(path, "w") as out:
        out.write("".join(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in pos.tolist()))
        out.write("".join(f"vt {u:.6f} {v:.6f}\n" for u, v in uv.tolist()))
        if with_normals:
            out.write("".join(f"vn {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in nrm.tolist()))
            out.write("".join(f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}\n" for a, b, c in f.tolist()))
        else:
            out.write("".join(f"f {a}/{a} {b}/{b} {c}/{c}\n" for a, b, c in f.tolist()))


def write_glb(path: Path, pos, nrm, uv, idx, tangents=None) -> None:
    """A one-primitive GLB; NORMAL and TANGENT only when given (formats/gltf/writer.write_glb always
    writes NORMAL, and the table needs files without)."""
    chunks, views, accs = [], [], []
    attrs = {}
    arrays = [("POSITION", pos, "VEC3"), ("TEXCOORD_0", np.column_stack([uv[:, 0], 1.0 - uv[:, 1]]), "VEC2")]
    if nrm is not None:
        arrays.append(("NORMAL", nrm, "VEC3"))
    if tangents is not None:
        arrays.append(("TANGENT", tangents, "VEC4"))
    offset = 0
    for name, arr, kind in arrays + [("indices", idx.reshape(-1), "SCALAR")]:
        raw = np.ascontiguousarray(arr, dtype="<u4" if name == "indices" else "<f4").tobytes()
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(raw)})
        acc = {"bufferView": len(views) - 1, "componentType": 5125 if name == "indices" else 5126}
        acc.update({"count": len(arr), "type": kind})
        if name == "POSITION":
            acc["min"], acc["max"] = arr.min(axis=0).tolist(), arr.max(axis=0).tolist()
        accs.append(acc)
        if name != "indices":
            attrs[name] = len(accs) - 1
        chunks.append(raw)
        offset += len(raw)
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attrs, "indices": len(accs) - 1, "mode": 4}]}],
        "accessors": accs,
        "bufferViews": views,
        "buffers": [{"byteLength": offset}],
    }
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary = b"".join(chunks)
    body = struct.pack("<II", len(js), GLB_JSON) + js + struct.pack("<II", len(binary), GLB_BIN) + binary
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


MESH_KINDS = {
    "obj+vn": "OBJ, vt + vn",
    "obj": "OBJ, vt only (normals computed)",
    "glb+n": "GLB, NORMAL",
    "glb+nt": "GLB, NORMAL + TANGENT",
    "glb": "GLB, no NORMAL (flat)",
    # the first OBJ drawn with `flat`, which reads no tangent: the Scene builds none (Scene.for_method)
    "obj+vn:flat": "OBJ, vt + vn, method flat (no tangents built)",
}


def make_meshes(work: Path, triangles: int, kinds) -> dict[str, Path]:
    """The files of one size (written once into `work`, reused by later runs)."""
    n = side_for(triangles)
    kinds = list(dict.fromkeys(k.split(":")[0] for k in kinds))  # "KIND:METHOD" draws KIND's file
    out = {k: work / f"grid{n}_{k.replace('+', '_')}.{k[:3]}" for k in kinds}
    if all(p.is_file() for p in out.values()):
        return out
    pos, nrm, uv, idx = grid(n)
    for kind, path in out.items():
        if path.is_file():
            continue
        if kind.startswith("obj"):
            write_obj(path, pos, nrm, uv, idx, kind == "obj+vn")
        else:
            tan = None
            if kind == "glb+nt":  # the tangents the loader would compute, stored in the file
                tan = compute_tangents(Mesh(pos, nrm, uv, idx))
            write_glb(path, pos, None if kind == "glb" else nrm, uv, idx, tan)
    return out


def make_map(work: Path, size: int, bits: int = 8) -> Path:
    path = work / f"normal{size}_{bits}.png"
    if path.is_file():
        return path
    yy, xx = np.mgrid[0:size, 0:size].astype(np.float32) * np.float32(2 * np.pi * 16 / size)
    n = np.stack([0.35 * np.sin(xx) * np.cos(yy), 0.35 * np.cos(xx) * np.sin(yy), np.ones_like(xx)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    if bits == 16:
        write_png16(path, np.rint((n * 0.5 + 0.5) * 65535).astype(np.uint16))
    else:
        Image.fromarray(np.rint((n * 0.5 + 0.5) * 255).astype(np.uint8)).save(path)
    return path


# -- the child ------------------------------------------------------------------------------
def _clock():
    t = time.perf_counter()
    return lambda: time.perf_counter() - t


def measure_mesh(path: Path, size=(1920, 1080), frames: int = 5, method: str = BASELINE) -> dict:
    res: dict = {}
    renderer = Renderer()
    material = Material(normal_map=bump_map())
    renderer.texture(material.normal_map)  # the map's upload is the maps table's, not this one's
    tracemalloc.start()
    el = _clock()
    mesh = load_mesh_file(path).mesh
    res["load_s"] = el()
    res["vertices"], res["triangles"] = len(mesh.positions), len(mesh.indices)
    if path.suffix == ".obj" and b"\nvn " not in path.read_bytes():
        el = _clock()
        angle_weighted_normals(mesh.positions, mesh.indices)  # once more, on its own, for its time
        res["normals_s"] = el()
    had_tangents = mesh.tangents is not None
    m = get_method(method)
    el = _clock()
    tan = tangents_for(mesh) if m.reads_tangents else None  # a method without them builds none
    res["tangents_s"] = 0.0 if had_tangents or tan is None else el()
    scene = Scene(mesh, material)
    el = _clock()
    data = interleaved(mesh, m.attributes, True)
    vbo, ibo = renderer.ctx.buffer(data), renderer.ctx.buffer(mesh.indices.astype(np.uint32))
    renderer.ctx.finish()
    res["upload_s"] = el()
    res["gpu_bytes"] = int(data.nbytes + ibo.size)
    vbo.release()
    ibo.release()
    del data
    res["traced_peak_bytes"] = int(tracemalloc.get_traced_memory()[1])  # load .. upload: the mesh's stages
    tracemalloc.reset_peak()
    el = _clock()
    renderer.render(scene, m, size)
    res["first_frame_s"] = el()
    res["frame_s"] = float(np.median([renderer.render(scene, m, size).seconds for _ in range(frames)]))
    arrays = (mesh.positions, mesh.normals, mesh.uvs, mesh.indices) + (() if tan is None else (tan,))
    res["mesh_bytes"] = int(sum(a.nbytes for a in arrays))
    res["method"] = method
    res["layout"] = vertex_layout(m, material)[0]
    res["frame_peak_bytes"] = int(tracemalloc.get_traced_memory()[1])  # the frames' readback
    return res


def measure_map(path: Path) -> dict:
    renderer = Renderer()
    tracemalloc.start()
    el = _clock()
    texels = load_image(path)
    res = {"read_s": el()}
    el = _clock()
    n = decode_normal_map(texels, path)
    res["decode_s"] = el()
    del texels
    el = _clock()
    tex = upload_texture(renderer.ctx, n)
    renderer.ctx.finish()
    res["upload_s"] = el()
    el = _clock()
    build_float_mipmaps(tex, n)  # as the renderer builds them (gl/mipmaps.py: on the CPU)
    renderer.ctx.finish()
    res["mipmaps_s"] = el()
    res["map_bytes"] = int(n.nbytes)
    res["traced_peak_bytes"] = int(tracemalloc.get_traced_memory()[1])
    return res


def peak_rss() -> int:
    """This process's peak resident set, bytes: VmHWM, which exec resets (ru_maxrss keeps the
    parent's peak across fork and exec, so a child started by a big parent would report it)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def main(argv: list[str]) -> int:
    case = json.loads(Path(argv[0]).read_text())
    path = Path(case["path"])
    res = measure_map(path) if case["kind"] == "map" else measure_mesh(path, method=case.get("method", BASELINE))
    res["maxrss_bytes"] = peak_rss()
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))  # a worker of lab/scaling/run.py, which reports its last stderr line
