"""Minimal glTF 2.0 / GLB reader that keeps TANGENT attributes (trimesh drops them).

Conventions: glTF's bitangent is ``w * cross(N, T.xyz)`` in a UV space whose v
axis points down the image.  We flip ``v' = 1 - v`` and the renderer flips image
rows on GPU upload, so that bitangent points towards +v', which is our OpenGL
convention: tangents need only the node transform (and a handedness flip for
mirroring transforms), never a UV-related sign change.

Not supported: sparse accessors, MAT accessors, skins, morph targets,
texture transforms and texture extensions.  Images are what Pillow gives
(a 16-bit RGB PNG arrives as 8-bit).  A zero-length NORMAL/TANGENT stays zero
rather than NaN.
"""

from __future__ import annotations

import base64
import io
import json
import struct
import urllib.parse
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import note_read
from polarbump_gl.geometry.vectors import unit_rows

_COMPONENTS = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
_NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
_MODES = {0: "POINTS", 1: "LINES", 2: "LINE_LOOP", 3: "LINE_STRIP", 5: "TRIANGLE_STRIP", 6: "TRIANGLE_FAN"}
# Quantized attributes are decoded by the generic accessor path, so this one is safe.
_SUPPORTED_REQUIRED = {"KHR_mesh_quantization"}
_GLB_JSON, _GLB_BIN = 0x4E4F534A, 0x004E4942


@dataclass
class GltfMaterial:
    name: str
    base_color_factor: np.ndarray
    base_color_image: Image.Image | None
    base_color_texcoord: int
    normal_image: Image.Image | None
    normal_scale: float
    normal_texcoord: int
    double_sided: bool


@dataclass
class GltfPrimitive:
    positions: np.ndarray
    normals: np.ndarray | None
    texcoords: list[np.ndarray]
    tangents: np.ndarray | None
    indices: np.ndarray
    material: GltfMaterial


def read_gltf(path) -> list[GltfPrimitive]:
    """Read every triangle primitive of the default scene, in world space."""
    try:
        reader = _Reader(Path(path))
        return reader.primitives()
    except (KeyError, TypeError, ValueError, AttributeError) as err:
        # Safety net for structurally wrong JSON (a string where a list belongs, ...).
        raise InputError(path, f"malformed glTF ({type(err).__name__}: {err})") from None


def _default_material() -> GltfMaterial:
    return GltfMaterial("default", np.ones(4), None, 0, None, 1.0, 0, False)


class _Reader:
    def __init__(self, path: Path):
        self.path = path
        self.bin_chunk: bytes | None = None
        self.doc = self._parse_container()
        self._buffers: dict[int, bytes] = {}
        self._images: dict[int, Image.Image] = {}
        self._materials: dict[int, GltfMaterial] = {}
        self._accessors: dict[int, np.ndarray] = {}
        version = str(self.doc.get("asset", {}).get("version", ""))
        if not version.startswith("2"):
            self.fail(f"glTF asset version {version or '(missing)'!r} is not 2.x")
        for ext in self.doc.get("extensionsRequired", []):
            if ext not in _SUPPORTED_REQUIRED:
                self.fail(f"requires unsupported extension {ext}")

    def fail(self, problem: str):
        raise InputError(self.path, problem)

    # --- container -------------------------------------------------------
    def _parse_container(self) -> dict:
        try:
            data = self.path.read_bytes()
        except OSError as err:
            self.fail(f"cannot read file ({err.strerror or err})")
        if data[:4] == b"glTF":
            json_bytes = self._parse_glb(data)
        else:
            json_bytes = data
        try:
            doc = json.loads(json_bytes.decode("utf-8-sig"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            what = (
                "GLB JSON chunk is not valid JSON"
                if data[:4] == b"glTF"
                else "not a glTF/GLB file (no GLB magic and not valid JSON)"
            )
            self.fail(what)
        if not isinstance(doc, dict):
            self.fail("not a glTF file (top-level JSON is not an object)")
        return doc

    def _parse_glb(self, data: bytes) -> bytes:
        if len(data) < 12:
            self.fail(f"truncated GLB header ({len(data)} of 12 bytes)")
        _, version, length = struct.unpack_from("<4sII", data)
        if version != 2:
            self.fail(f"GLB version {version} is not supported (need 2)")
        if length > len(data):
            self.fail(f"truncated GLB: header says {length} bytes, file has {len(data)}")
        chunks, offset = [], 12
        while offset < length:
            if offset + 8 > length:
                self.fail(f"truncated GLB chunk header at byte {offset}")
            clen, ctype = struct.unpack_from("<II", data, offset)
            if offset + 8 + clen > length:
                self.fail(f"truncated GLB chunk {len(chunks)}: needs {clen} bytes, {length - offset - 8} left")
            chunks.append((ctype, data[offset + 8 : offset + 8 + clen]))
            offset += 8 + clen
        if not chunks or chunks[0][0] != _GLB_JSON:
            self.fail("GLB has no JSON chunk first")
        if len(chunks) > 1 and chunks[1][0] == _GLB_BIN:
            self.bin_chunk = chunks[1][1]
        return chunks[0][1]

    # --- indexed lookups ---------------------------------------------------
    def item(self, kind: str, index, what: str) -> dict:
        items = self.doc.get(kind, [])
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(items):
            self.fail(f"{what} index {index} out of range (file has {len(items)} {kind})")
        return items[index]

    def _uri_bytes(self, uri: str, what: str) -> bytes:
        if uri.startswith("data:"):
            head, _, payload = uri.partition(",")
            try:
                if head.endswith(";base64"):
                    return base64.b64decode(payload, validate=True)
                return urllib.parse.unquote_to_bytes(payload)
            except ValueError:
                self.fail(f"{what} has a bad base64 data: URI")
        file = self.path.parent / urllib.parse.unquote(uri)
        note_read(file)
        try:
            return file.read_bytes()
        except OSError as err:
            self.fail(f"{what} file {str(file)!r} cannot be read ({err.strerror or err})")

    def buffer(self, index: int) -> bytes:
        if index not in self._buffers:
            buf = self.item("buffers", index, "buffer")
            if "uri" in buf:
                data = self._uri_bytes(buf["uri"], f"buffer {index}")
            elif index == 0 and self.bin_chunk is not None:
                data = self.bin_chunk
            else:
                self.fail(f"buffer {index} has no uri and there is no GLB BIN chunk")
            need = int(buf["byteLength"])
            if len(data) < need:
                self.fail(f"buffer {index} is truncated: byteLength says {need} bytes, got {len(data)}")
            self._buffers[index] = data[:need]
        return self._buffers[index]

    def buffer_view(self, index: int) -> tuple[bytes, int, int, int | None]:
        """Return (buffer data, start, end, byteStride) with bounds checked."""
        view = self.item("bufferViews", index, "bufferView")
        buf_index = view["buffer"]
        data = self.buffer(buf_index)
        start = int(view.get("byteOffset", 0))
        end = start + int(view["byteLength"])
        if start < 0 or end > len(data):
            self.fail(
                f"bufferView {index} reads bytes {start}..{end} past the end of buffer {buf_index} ({len(data)} bytes)"
            )
        return data, start, end, view.get("byteStride")

    # --- accessors ---------------------------------------------------------
    def accessor(self, index: int) -> np.ndarray:
        """Accessor as a (count, ncomp) float64 or int64 array; normalized ints mapped to floats."""
        if index in self._accessors:
            return self._accessors[index]
        acc = self.item("accessors", index, "accessor")
        if "sparse" in acc:
            self.fail("sparse accessors are not supported")
        ctype, atype, count = acc["componentType"], acc["type"], int(acc["count"])
        if ctype not in _COMPONENTS:
            self.fail(f"accessor {index} has unknown componentType {ctype}")
        if atype not in _NCOMP:
            self.fail(f"accessor {index} has unsupported type {atype}")
        dtype, ncomp = np.dtype(_COMPONENTS[ctype]), _NCOMP[atype]
        if count < 1:
            self.fail(f"accessor {index} has count {count}")
        if "bufferView" not in acc:
            arr = np.zeros((count, ncomp), dtype)  # spec: no bufferView means all zeros
        else:
            data, vstart, vend, stride = self.buffer_view(acc["bufferView"])
            elem = dtype.itemsize * ncomp
            stride = int(stride or elem)
            if stride < elem:
                self.fail(f"accessor {index}: byteStride {stride} is smaller than its element ({elem} bytes)")
            start = vstart + int(acc.get("byteOffset", 0))
            end = start + stride * (count - 1) + elem
            if end > vend:
                self.fail(
                    f"accessor {index} reads bytes {start}..{end} past the end of "
                    f"bufferView {acc['bufferView']} (bytes {vstart}..{vend}, "
                    f"buffer of {len(data)} bytes)"
                )
            arr = np.ndarray((count, ncomp), dtype, buffer=data, offset=start, strides=(stride, dtype.itemsize)).copy()
        if dtype.kind == "f":
            out = arr.astype(np.float64)
        elif acc.get("normalized", False):
            info = np.iinfo(dtype)
            out = np.maximum(arr.astype(np.float64) / info.max, -1.0)
        else:
            out = arr.astype(np.int64)
        self._accessors[index] = out
        return out

    def attribute(self, attrs: dict, name: str, ncomp: int, where: str, count: int | None):
        arr = self.accessor(attrs[name])
        if arr.shape[1] != ncomp:
            self.fail(f"{where}: {name} has {arr.shape[1]} components, expected {ncomp}")
        if count is not None and len(arr) != count:
            self.fail(f"{where}: {name} has {len(arr)} elements but POSITION has {count}")
        arr = arr.astype(np.float64)
        if not np.isfinite(arr).all():
            self.fail(f"{where}: {name} contains NaN or Inf")
        return arr

    # --- images / materials -----------------------------------------------
    def image(self, index: int) -> Image.Image:
        if index not in self._images:
            img = self.item("images", index, "image")
            if "bufferView" in img:
                data, start, end, _ = self.buffer_view(img["bufferView"])
                raw = data[start:end]
            elif "uri" in img:
                raw = self._uri_bytes(img["uri"], f"image {index}")
            else:
                self.fail(f"image {index} has neither uri nor bufferView")
            try:
                pil = Image.open(io.BytesIO(raw))
                pil.load()
            except Exception as err:  # Pillow raises many unrelated types on corrupt data
                self.fail(f"image {index} cannot be decoded ({err})")
            self._images[index] = pil
        return self._images[index]

    def texture_image(self, info: dict | None, what: str) -> tuple[Image.Image | None, int]:
        if info is None:
            return None, 0
        tex = self.item("textures", info["index"], f"{what} texture")
        if "source" not in tex:
            self.fail(f"texture {info['index']} has no image source (texture extensions are not supported)")
        return self.image(tex["source"]), int(info.get("texCoord", 0))

    def material(self, index: int | None) -> GltfMaterial:
        if index is None:
            return self._materials.setdefault(-1, _default_material())
        if index not in self._materials:
            mat = self.item("materials", index, "material")
            pbr = mat.get("pbrMetallicRoughness", {})
            factor = np.array(pbr.get("baseColorFactor", [1, 1, 1, 1]), dtype=np.float64)
            if factor.shape != (4,):
                self.fail(f"material {index}: baseColorFactor must have 4 numbers")
            base, base_tc = self.texture_image(pbr.get("baseColorTexture"), "baseColor")
            normal_info = mat.get("normalTexture")
            normal, normal_tc = self.texture_image(normal_info, "normal")
            scale = float(normal_info.get("scale", 1.0)) if normal_info else 1.0
            self._materials[index] = GltfMaterial(
                str(mat.get("name", f"material_{index}")),
                factor,
                base,
                base_tc,
                normal,
                scale,
                normal_tc,
                bool(mat.get("doubleSided", False)),
            )
        return self._materials[index]

    # --- scene graph ---------------------------------------------------------
    def primitives(self) -> list[GltfPrimitive]:
        out: list[GltfPrimitive] = []
        nodes = self.doc.get("nodes", [])
        if self.doc.get("scenes"):
            scene = self.item("scenes", self.doc.get("scene", 0), "scene")
            roots = scene.get("nodes", [])
        elif nodes:
            children = {c for n in nodes for c in n.get("children", [])}
            roots = [i for i in range(len(nodes)) if i not in children]
        else:
            # No scene graph at all: show every mesh untransformed.
            for m in range(len(self.doc.get("meshes", []))):
                out += self.mesh_primitives(m, np.eye(4))
            return out
        for root in roots:
            self.walk(root, np.eye(4), set(), out)
        return out

    def walk(self, index: int, parent: np.ndarray, path: set, out: list):
        node = self.item("nodes", index, "node")
        if index in path:
            self.fail(f"node graph has a cycle through node {index}")
        world = parent @ _local_matrix(node, index, self)
        if abs(np.linalg.det(world[:3, :3])) < 1e-300:
            return  # a zero scale hides the node and its children (valid glTF): nothing to draw
        if "mesh" in node:
            out += self.mesh_primitives(node["mesh"], world)
        for child in node.get("children", []):
            self.walk(child, world, path | {index}, out)

    def mesh_primitives(self, mesh_index: int, world: np.ndarray) -> list[GltfPrimitive]:
        mesh = self.item("meshes", mesh_index, "mesh")
        return [self.primitive(p, f"mesh {mesh_index} primitive {i}", world) for i, p in enumerate(mesh["primitives"])]

    def primitive(self, prim: dict, where: str, world: np.ndarray) -> GltfPrimitive:
        mode = prim.get("mode", 4)
        if mode != 4:
            self.fail(f"{where} uses mode {mode} ({_MODES.get(mode, '?')}); only TRIANGLES (4) is supported")
        attrs = prim["attributes"]
        if "POSITION" not in attrs:
            self.fail(f"{where} has no POSITION attribute")
        pos = self.attribute(attrs, "POSITION", 3, where, None)
        count = len(pos)
        m3, t = world[:3, :3], world[:3, 3]
        positions = pos @ m3.T + t
        normals = tangents = None
        if "NORMAL" in attrs:
            nrm = self.attribute(attrs, "NORMAL", 3, where, count)
            normals = unit_rows(nrm @ np.linalg.inv(m3))[0]  # row-vector form of inv(M)^T @ n
        if "TANGENT" in attrs:
            tan = self.attribute(attrs, "TANGENT", 4, where, count)
            flip = -1.0 if np.linalg.det(m3) < 0 else 1.0
            w = np.where(tan[:, 3] < 0, -1.0, 1.0) * flip
            tangents = np.column_stack([unit_rows(tan[:, :3] @ m3.T)[0], w])
        texcoords, k = [], 0
        while f"TEXCOORD_{k}" in attrs:
            uv = self.attribute(attrs, f"TEXCOORD_{k}", 2, where, count)
            texcoords.append(np.column_stack([uv[:, 0], 1.0 - uv[:, 1]]))
            k += 1
        if "indices" in prim:
            idx = self.accessor(prim["indices"])
            if idx.shape[1] != 1 or idx.dtype.kind != "i":
                self.fail(f"{where}: indices must be a SCALAR unsigned integer accessor")
            idx = idx[:, 0]
        else:
            idx = np.arange(count, dtype=np.int64)
        if len(idx) % 3:
            self.fail(f"{where}: {len(idx)} indices is not a multiple of 3")
        if len(idx) and (idx.max() >= count or idx.min() < 0):
            bad = int(idx.max() if idx.max() >= count else idx.min())
            self.fail(f"{where}: index {bad} out of range of {count} vertices")
        return GltfPrimitive(
            positions,
            normals,
            texcoords,
            tangents,
            idx.reshape(-1, 3).astype(np.int64),
            self.material(prim.get("material")),
        )


def _local_matrix(node: dict, index: int, reader: _Reader) -> np.ndarray:
    if "matrix" in node:
        m = np.array(node["matrix"], dtype=np.float64)
        if m.shape != (16,) or not np.isfinite(m).all():
            reader.fail(f"node {index}: matrix must be 16 finite numbers")
        return m.reshape(4, 4).T  # glTF stores column-major
    t = np.array(node.get("translation", [0, 0, 0]), dtype=np.float64)
    q = np.array(node.get("rotation", [0, 0, 0, 1]), dtype=np.float64)
    s = np.array(node.get("scale", [1, 1, 1]), dtype=np.float64)
    if t.shape != (3,) or q.shape != (4,) or s.shape != (3,) or not np.isfinite(np.r_[t, q, s]).all():
        reader.fail(f"node {index}: bad translation/rotation/scale")
    qn = np.linalg.norm(q)
    if qn == 0:
        reader.fail(f"node {index}: rotation quaternion has zero length")
    x, y, z, w = q / qn
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    m = np.eye(4)
    m[:3, :3] = rot * s  # R @ diag(s)
    m[:3, 3] = t
    return m


# --- writing ---------------------------------------------------------------------------------
def write_glb(path, parts: list, materials: list[dict]) -> Path:
    """Write a GLB: one node and one TRIANGLES primitive per (Mesh, material index) in `parts`.

    materials: dicts with "name", "normal_png" (PNG bytes or None), "normal_scale",
    "base_color" (linear RGB) and "double_sided". The Mesh's uv (v up) is stored as glTF's
    (u, 1 - v); its tangents, when it has them, as TANGENT. Written atomically.
    """
    binary = bytearray()
    views, accessors = [], []

    def view(raw: bytes) -> int:
        binary.extend(b"\0" * (-len(binary) % 4))
        views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(raw)})
        binary.extend(raw)
        return len(views) - 1

    def accessor(arr: np.ndarray, ctype: int, kind: str, bounds: bool = False) -> int:
        dtype = "<f4" if ctype == 5126 else "<u4"
        acc = {
            "bufferView": view(np.ascontiguousarray(arr, dtype=dtype).tobytes()),
            "componentType": ctype,
            "count": len(arr),
            "type": kind,
        }
        if bounds:
            acc["min"], acc["max"] = arr.min(axis=0).tolist(), arr.max(axis=0).tolist()
        accessors.append(acc)
        return len(accessors) - 1

    images, textures, mats = [], [], []
    for m in materials:
        entry = {
            "name": m.get("name", f"material_{len(mats)}"),
            "doubleSided": bool(m.get("double_sided", False)),
            "pbrMetallicRoughness": {
                "baseColorFactor": [*map(float, m.get("base_color", (1, 1, 1))), 1.0],
                "metallicFactor": 0.0,
            },
        }
        if m.get("normal_png") is not None:
            images.append({"bufferView": view(m["normal_png"]), "mimeType": "image/png"})
            textures.append({"source": len(images) - 1})
            entry["normalTexture"] = {"index": len(textures) - 1, "scale": float(m.get("normal_scale", 1.0))}
        mats.append(entry)
    meshes, nodes = [], []
    for mesh, material in parts:
        pos = mesh.positions.astype(np.float32)
        attrs = {
            "POSITION": accessor(pos, 5126, "VEC3", bounds=True),
            "NORMAL": accessor(mesh.normals, 5126, "VEC3"),
            "TEXCOORD_0": accessor(np.column_stack([mesh.uvs[:, 0], 1.0 - mesh.uvs[:, 1]]), 5126, "VEC2"),
        }
        if mesh.tangents is not None:
            attrs["TANGENT"] = accessor(mesh.tangents, 5126, "VEC4")
        prim = {
            "attributes": attrs,
            "indices": accessor(mesh.indices.reshape(-1), 5125, "SCALAR"),
            "material": int(material),
            "mode": 4,
        }
        meshes.append({"name": mesh.name, "primitives": [prim]})
        nodes.append({"mesh": len(meshes) - 1, "name": mesh.name})
    binary.extend(b"\0" * (-len(binary) % 4))
    doc = {
        "asset": {"version": "2.0", "generator": "polarbump_gl"},
        "scene": 0,
        "scenes": [{"nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": mats,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(binary)}],
    }
    if images:
        doc["images"], doc["textures"] = images, textures
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), _GLB_JSON) + js + struct.pack("<II", len(binary), _GLB_BIN) + bytes(binary)
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(f".{p.name}.tmp")
    tmp.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    tmp.replace(p)
    return p
