"""glTF 2.0 / GLB data: the container, buffers, views, accessors, images and materials,
every stated size checked against what the file holds (see reader.py)."""

from __future__ import annotations

import base64
import logging
import os
import struct
import urllib.parse
from dataclasses import dataclass, field
from pathlib import Path
from typing import NoReturn

import numpy as np
from PIL import Image

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import check_input, check_name, parse_json, read_input
from polarbump_gl.formats.gltf.converters import CONVERTERS, unsupported
from polarbump_gl.formats.gltf.pbr import read_pbr
from polarbump_gl.formats.gltf.schema import GLTF
from polarbump_gl.formats.gltf.sparse import apply_sparse
from polarbump_gl.formats.gltf.texture_transform import alpha_mode, check_extensions, sampler_wrap, texture_transform
from polarbump_gl.formats.maps.decode import open_image
from polarbump_gl.formats.schema import validate

log = logging.getLogger("polarbump_gl")

_COMPONENTS = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
_NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
_GLB_JSON, _GLB_BIN = 0x4E4F534A, 0x004E4942
MAX_ZERO_COUNT = 1 << 24  # elements of an accessor without a bufferView (16,777,216)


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
    # KHR_texture_transform of each texture, 3x3 in glTF UV space (texture_transform.py)
    base_color_transform: np.ndarray = field(default_factory=lambda: np.eye(3))
    normal_transform: np.ndarray = field(default_factory=lambda: np.eye(3))
    alpha_cutoff: float | None = None  # alphaMode MASK's cutoff; None: opaque
    # each texture's sampler wrapS, wrapT as "repeat" or "clamp" (texture_transform.sampler_wrap)
    base_color_wrap: tuple[str, str] = ("repeat", "repeat")
    normal_wrap: tuple[str, str] = ("repeat", "repeat")
    pbr: dict = field(default_factory=dict)  # metallic-roughness, occlusion, emissive (gltf/pbr.py)


@dataclass
class GltfPrimitive:
    positions: np.ndarray
    normals: np.ndarray | None
    texcoords: list[np.ndarray]
    tangents: np.ndarray | None
    indices: np.ndarray
    material: GltfMaterial


def _default_material() -> GltfMaterial:
    return GltfMaterial("default", np.ones(4), None, 0, None, 1.0, 0, False)


class Reader:
    def __init__(self, path: Path):
        self.path = path
        self.bin_chunk: bytes | None = None
        self.doc = self._parse_container()
        self._buffers: dict[int, bytes] = {}
        self._images: dict[int, Image.Image | None] = {}
        self._materials: dict[int, GltfMaterial] = {}
        self.warned_samplers: set[int] = set()
        self._accessors: dict[int, np.ndarray] = {}
        version = str(self.dict_(self.doc.get("asset", {}), "asset").get("version", ""))
        if not version.startswith("2"):
            self.fail(f"glTF asset version {version or '(missing)'!r} is not 2.x")
        check_extensions(self)  # quantized attributes: the generic accessor path decodes them

    def fail(self, problem: str) -> NoReturn:
        raise InputError(self.path, problem)

    def int_(self, value, what: str, lo: int = 0, hi: int = 1 << 53) -> int:
        """A JSON integer lo..hi (3.0 counts; true, 1.5, 1e400 and strings do not)."""
        if isinstance(value, float) and np.isfinite(value) and value.is_integer():
            value = int(value)
        if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
            self.fail(f"{what} must be an integer from {lo} to {hi}, got {str(value)[:40]}")
        return value

    def float_(self, value, what: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
            self.fail(f"{what} must be a finite number, got {str(value)[:40]}")
        return float(value)

    def dict_(self, value, what: str) -> dict:
        if not isinstance(value, dict):
            self.fail(f"{what} must be a JSON object")
        return value

    def list_(self, value, what: str) -> list:
        if not isinstance(value, list):
            self.fail(f"{what} must be a JSON list")
        return value

    # --- container -------------------------------------------------------
    def _parse_container(self) -> dict:
        data = read_input(self.path, "glTF file")
        glb = data[:4] == b"glTF"
        json_bytes = self._parse_glb(data) if glb else data
        try:
            doc = parse_json(json_bytes, self.path, "GLB JSON chunk" if glb else "glTF JSON")
        except InputError as err:
            if "nests" in err.problem or "limit" in err.problem or glb:
                raise
            self.fail(f"not a glTF/GLB file (no GLB magic and not valid JSON: {err.problem})")
        if not isinstance(doc, dict):
            self.fail("not a glTF file (top-level JSON is not an object)")
        validate(doc, GLTF, self.path)  # every key read below, declared in schema.py
        return doc

    def _parse_glb(self, data: bytes) -> bytes:
        if len(data) < 12:
            self.fail(f"truncated GLB header ({len(data)} of 12 bytes)")
        _, version, length = struct.unpack_from("<4sII", data)
        if version != 2:
            self.fail(f"GLB version {version} is not supported (need 2)")
        if length > len(data):
            self.fail(f"truncated GLB: header says {length} bytes, file has {len(data)}")
        chunks: list[tuple[int, bytes]] = []
        offset = 12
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
        items = self.list_(self.doc.get(kind, []), f"{kind!r}")
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(items):
            self.fail(f"{what} index {index} out of range (file has {len(items)} {kind})")
        return self.dict_(items[index], f"{kind}[{index}]")

    def _uri_bytes(self, uri, what: str, need: int | None = None) -> bytes:
        """The bytes a uri names (a data: URI or a file beside the glTF); at most `need` of a file."""
        if not isinstance(uri, str):
            self.fail(f"{what} uri must be a string")
        if uri.startswith("data:"):
            head, _, payload = uri.partition(",")
            try:
                if head.endswith(";base64"):
                    return base64.b64decode(payload, validate=True)
                return urllib.parse.unquote_to_bytes(payload)
            except ValueError:
                self.fail(f"{what} has a bad base64 data: URI")
        file = check_name(self.path.parent / urllib.parse.unquote(uri))
        size = check_input(file, f"{what} file").stat().st_size
        if need is not None and size < need:
            self.fail(f"{what} is truncated: byteLength says {need} bytes, {file.name} has {size}")
        return read_input(file, f"{what} file", size if need is None else max(size, need))[: need or None]

    def buffer(self, index: int) -> bytes:
        if index not in self._buffers:
            buf = self.item("buffers", index, "buffer")
            need = self.int_(buf.get("byteLength"), f"buffer {index} byteLength", 1)
            if "uri" in buf:
                data = self._uri_bytes(buf["uri"], f"buffer {index}", need)
            elif index == 0 and self.bin_chunk is not None:
                data = self.bin_chunk
            else:
                self.fail(f"buffer {index} has no uri and there is no GLB BIN chunk")
            if len(data) < need:
                self.fail(f"buffer {index} is truncated: byteLength says {need} bytes, got {len(data)}")
            self._buffers[index] = data[:need]
        return self._buffers[index]

    def buffer_view(self, index: int) -> tuple[bytes, int, int, int | None]:
        """Return (buffer data, start, end, byteStride) with bounds checked."""
        view = self.item("bufferViews", index, "bufferView")
        buf_index = self.int_(view.get("buffer"), f"bufferView {index} buffer")
        data = self.buffer(buf_index)
        start = self.int_(view.get("byteOffset", 0), f"bufferView {index} byteOffset")
        end = start + self.int_(view.get("byteLength"), f"bufferView {index} byteLength", 1)
        if start < 0 or end > len(data):
            self.fail(
                f"bufferView {index} reads bytes {start}..{end} past the end of buffer {buf_index} ({len(data)} bytes)"
            )
        stride = view.get("byteStride")
        return data, start, end, None if stride is None else self.int_(stride, f"bufferView {index} byteStride", 4, 252)

    # --- accessors ---------------------------------------------------------
    def accessor(self, index: int) -> np.ndarray:
        """Accessor as a (count, ncomp) float64 or int64 array; normalized ints mapped to floats."""
        if index in self._accessors:
            return self._accessors[index]
        acc = self.item("accessors", index, "accessor")
        ctype, atype = acc.get("componentType"), acc.get("type")
        count = self.int_(acc.get("count"), f"accessor {index} count", 1, 1 << 32)
        if not isinstance(ctype, int) or ctype not in _COMPONENTS:
            self.fail(f"accessor {index} has unknown componentType {ctype}")
        if not isinstance(atype, str) or atype not in _NCOMP:
            self.fail(f"accessor {index} has unsupported type {atype}")
        dtype, ncomp = np.dtype(_COMPONENTS[ctype]), _NCOMP[atype]
        if "bufferView" not in acc:
            if count > MAX_ZERO_COUNT:
                self.fail(f"accessor {index} has count {count} and no bufferView; the limit is {MAX_ZERO_COUNT}")
            arr = np.zeros((count, ncomp), dtype)  # spec: no bufferView means all zeros
        else:
            data, vstart, vend, stride = self.buffer_view(acc["bufferView"])
            elem = dtype.itemsize * ncomp
            stride = int(stride or elem)
            if stride < elem:
                self.fail(f"accessor {index}: byteStride {stride} is smaller than its element ({elem} bytes)")
            start = vstart + self.int_(acc.get("byteOffset", 0), f"accessor {index} byteOffset")
            end = start + stride * (count - 1) + elem
            if end > vend:
                self.fail(
                    f"accessor {index} reads bytes {start}..{end} past the end of "
                    f"bufferView {acc['bufferView']} (bytes {vstart}..{vend}, "
                    f"buffer of {len(data)} bytes)"
                )
            arr = np.ndarray((count, ncomp), dtype, buffer=data, offset=start, strides=(stride, dtype.itemsize)).copy()
        if "sparse" in acc:
            arr = apply_sparse(self, index, acc, arr)  # on a copy or on zeros: writable
        if dtype.kind == "f":
            out = arr.astype(np.float64)  # NaN/Inf in an attribute are refused by attribute()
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
    def image(self, index: int) -> Image.Image | None:
        """The decoded image, or None (after a warning, as for a missing MTL texture) when its
        uri names a file that does not exist."""
        if index not in self._images:
            img = self.item("images", index, "image")
            if "bufferView" in img:
                data, start, end, _ = self.buffer_view(img["bufferView"])
                raw = data[start:end]
            elif "uri" in img:
                uri = img["uri"]
                file = (
                    None
                    if not isinstance(uri, str) or uri.startswith("data:")
                    else self.path.parent / urllib.parse.unquote(uri)
                )
                if file is not None and not os.path.lexists(file):
                    log.warning("%s: image %d: %s not found; rendering without it", self.path, index, file)
                    self._images[index] = None
                    return None
                raw = self._uri_bytes(uri, f"image {index}")
            else:
                self.fail(f"image {index} has neither uri nor bufferView")
            self._images[index] = open_image(raw, f"{self.path} (image {index})")
        return self._images[index]

    def texture_image(
        self, info: dict | None, what: str
    ) -> tuple[Image.Image | None, int, np.ndarray, tuple[str, str]]:
        """(image, TEXCOORD set, KHR_texture_transform matrix, wrap modes) of a textureInfo."""
        if info is None:
            return None, 0, np.eye(3), ("repeat", "repeat")
        info = self.dict_(info, f"{what}Texture")
        tex = self.item("textures", info.get("index"), f"{what} texture")
        if "source" not in tex:
            exts = [e for e in self.dict_(tex.get("extensions", {}), "texture extensions") if e in CONVERTERS]
            if exts:  # a KTX2 texture without a PNG/JPEG fallback
                self.fail(f"texture {info['index']}: {unsupported(exts[0], self.path)}")
            self.fail(f"texture {info['index']} has no image source (texture extensions are not supported)")
        matrix, override = texture_transform(self, info, what)
        tc = self.int_(info.get("texCoord", 0), f"{what}Texture texCoord", 0, 31) if override is None else override
        return self.image(tex["source"]), tc, matrix, sampler_wrap(self, tex, what)

    def material(self, index: int | None) -> GltfMaterial:
        if index is None:
            return self._materials.setdefault(-1, _default_material())
        if index not in self._materials:
            mat = self.item("materials", index, "material")
            pbr = self.dict_(mat.get("pbrMetallicRoughness", {}), f"material {index} pbrMetallicRoughness")
            raw = self.list_(pbr.get("baseColorFactor", [1, 1, 1, 1]), f"material {index} baseColorFactor")
            if len(raw) != 4:
                self.fail(f"material {index}: baseColorFactor must have 4 numbers")
            factor = np.array([self.float_(x, f"material {index} baseColorFactor") for x in raw])
            if factor.min() < 0 or factor.max() > 1e6:
                self.fail(f"material {index}: baseColorFactor must be in 0 .. 1 (got {factor.tolist()})")
            base, base_tc, base_m, base_wrap = self.texture_image(pbr.get("baseColorTexture"), "baseColor")
            normal_info = mat.get("normalTexture")
            normal, normal_tc, normal_m, normal_wrap = self.texture_image(normal_info, "normal")
            name = str(mat.get("name", f"material_{index}"))
            cutoff = alpha_mode(self, mat, index, name)
            scale = (
                self.float_(normal_info.get("scale", 1.0), f"material {index} normalTexture scale")
                if normal_info
                else 1.0
            )
            self._materials[index] = GltfMaterial(
                name,
                factor,
                base,
                base_tc,
                normal,
                scale,
                normal_tc,
                bool(mat.get("doubleSided", False)),
                base_m,
                normal_m,
                cutoff,
                base_wrap,
                normal_wrap,
                read_pbr(self, mat, pbr, index),
            )
        return self._materials[index]
