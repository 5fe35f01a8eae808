"""The inputs of the whole-job table (lab/jobs/run.py): files a user would bring, written once.

- a 1M-triangle OBJ with `vt` and `vn` (the scaling table's wavy grid, lab/scaling/cases.py);
- a glTF whose material has three 4096^2 JPEG maps: base colour, normal, metallic-roughness
  (the last one is read by neither renderer's Blinn-Phong but is loaded by pyrender and is what
  real files carry).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from PIL import Image

from polarbump_gl.builtin.primitives import bump_normals, uv_sphere
from polarbump_gl.lab.scaling.cases import grid, side_for, write_obj

MAP_SIDE = 4096


def big_obj(work: Path, triangles: int = 1_000_000) -> Path:
    path = work / f"grid_{triangles}.obj"
    if not path.exists():
        pos, nrm, uv, idx = grid(side_for(triangles))
        write_obj(path, pos, nrm, uv, idx, with_normals=True)
    return path


def _jpeg(path: Path, pixels: np.ndarray) -> None:
    Image.fromarray(pixels).save(path, format="JPEG", quality=90)


def _maps(side: int) -> dict[str, np.ndarray]:
    """Base colour (a hue ramp with fine stripes), a bumpy normal map, metallic-roughness."""
    y, x = np.mgrid[0:side, 0:side].astype(np.float32) / side
    stripes = 0.5 + 0.5 * np.sin(x * 400.0) * np.cos(y * 300.0)
    base = np.stack([x, y, stripes], axis=2)
    normal = bump_normals(side // 8, bumps=4)  # one tile, repeated: a map of real normals
    normal = np.tile(normal, (8, 8, 1))
    mr = np.stack([np.zeros_like(x), 0.3 + 0.4 * stripes, 0.2 * x], axis=2)
    enc = {"base": base, "normal": (normal + 1.0) * 0.5, "mr": mr}
    return {k: np.clip(np.rint(v * 255.0), 0, 255).astype(np.uint8) for k, v in enc.items()}


def big_gltf(work: Path, side: int = MAP_SIDE) -> Path:
    """A UV sphere (32k triangles) with three side^2 JPEG maps, as .gltf + .bin + .jpg."""
    path = work / f"maps{side}.gltf"
    if path.exists():
        return path
    for name, px in _maps(side).items():
        _jpeg(work / f"maps{side}_{name}.jpg", px)
    m = uv_sphere(1.0, 128, 128, uv_repeat=(2.0, 1.0), name="sphere")
    arrays = [
        (m.positions.astype(np.float32), "VEC3"),
        (m.normals.astype(np.float32), "VEC3"),
        (np.column_stack([m.uvs[:, 0], 1.0 - m.uvs[:, 1]]).astype(np.float32), "VEC2"),
        (m.indices.reshape(-1).astype(np.uint32), "SCALAR"),
    ]
    blob, views, accessors = bytearray(), [], []
    for arr, kind in arrays:
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": arr.nbytes})
        acc = {"bufferView": len(views) - 1, "componentType": 5125 if kind == "SCALAR" else 5126}
        acc.update(count=len(arr), type=kind)
        if kind == "VEC3" and not accessors:
            acc["min"], acc["max"] = arr.min(axis=0).tolist(), arr.max(axis=0).tolist()
        accessors.append(acc)
        blob.extend(arr.tobytes())
    (work / f"maps{side}.bin").write_bytes(bytes(blob))
    names = ("base", "normal", "mr")
    doc = {
        "asset": {"version": "2.0", "generator": "polarbump_gl lab/jobs/inputs.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3}]}],
        "materials": [
            {
                "pbrMetallicRoughness": {
                    "baseColorTexture": {"index": 0},
                    "metallicRoughnessTexture": {"index": 2},
                    "metallicFactor": 0.0,
                },
                "normalTexture": {"index": 1},
            }
        ],
        "images": [{"uri": f"maps{side}_{n}.jpg"} for n in names],
        "textures": [{"source": i} for i in range(3)],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(blob), "uri": f"maps{side}.bin"}],
    }
    doc["meshes"][0]["primitives"][0]["material"] = 0
    path.write_text(json.dumps(doc))
    return path
