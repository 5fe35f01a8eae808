"""Draco-compressed copies of glTF files, made in the tests with DracoPy's encoder (the draco
extra): the same document with the primitive's attributes and indices moved into one
KHR_draco_mesh_compression bufferView, as Draco's own glTF encoder lays them out."""

from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np

from polarbump_gl.formats.gltf.container import Reader

EXT = "KHR_draco_mesh_compression"
_DRACO_TYPES = {0: "POSITION", 1: "NORMAL", 3: "TEXCOORD_0", 4: "TANGENT"}  # Draco attribute types, TANGENT generic


def read_glb(path: Path) -> tuple[dict, bytes]:
    data = path.read_bytes()
    n = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20 : 20 + n])
    m = struct.unpack_from("<I", data, 20 + n)[0]
    return doc, data[28 + n : 28 + n + m]


def write_glb(path: Path, doc: dict, binary: bytes) -> Path:
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return path


def draco_copy(src: Path, dst: Path, bits: int = 14, ids: dict | None = None) -> tuple[Path, dict]:
    """dst: src's first primitive Draco-compressed (every attribute quantised to `bits`);
    returns it and the attribute ids, or writes `ids` instead of the encoder's (to test a wrong map)."""
    import DracoPy

    reader = Reader(src)
    doc, binary = read_glb(src)
    prim = doc["meshes"][0]["primitives"][0]
    attrs = prim["attributes"]
    arrays = {name: reader.accessor(i) for name, i in attrs.items()}
    faces = reader.accessor(prim["indices"]).reshape(-1, 3).astype(np.uint32)
    extra = {7: arrays["TANGENT"]} if "TANGENT" in arrays else None
    encoded = DracoPy.encode(
        arrays["POSITION"],
        faces,
        quantization_bits=bits,
        preserve_order=True,
        tex_coord=arrays.get("TEXCOORD_0"),
        normals=arrays.get("NORMAL"),
        generic_attributes=extra,
    )
    found = {_DRACO_TYPES[a["attribute_type"]]: a["unique_id"] for a in DracoPy.decode(encoded).attributes}
    for index in [*attrs.values(), prim["indices"]]:
        acc = doc["accessors"][index]
        acc.pop("bufferView", None)
        acc.pop("byteOffset", None)
    binary = binary + b"\0" * (-len(binary) % 4)
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(encoded)})
    binary += encoded
    doc["buffers"][0]["byteLength"] = len(binary)
    prim["extensions"] = {EXT: {"bufferView": len(doc["bufferViews"]) - 1, "attributes": ids or found}}
    doc["extensionsUsed"] = [*doc.get("extensionsUsed", []), EXT]
    doc["extensionsRequired"] = [*doc.get("extensionsRequired", []), EXT]
    return write_glb(dst, doc, binary), found
