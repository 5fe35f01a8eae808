"""KHR_draco_mesh_compression: a primitive's attributes and indices decoded by DracoPy (the
optional `draco` extra, pyproject.toml), put where the reader reads accessors.

The extension (KhronosGroup/glTF, extensions/2.0/Khronos/KHR_draco_mesh_compression) keeps each
compressed attribute's accessor (its type, count and normalized flag; no bufferView) and names,
per attribute semantic, the Draco attribute's unique id in the compressed bufferView. The
decoded values stand for those accessors, and the decoded faces for the indices accessor;
attributes the extension does not name are read from their own accessors. A file that only
uses the extension (its accessors also have bufferViews) is read uncompressed without DracoPy.
"""

from __future__ import annotations

import numpy as np

EXTENSION = "KHR_draco_mesh_compression"
INSTALL = 'pip install -e ".[draco]"'
_NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
_INTS = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4"}


def decode_primitive(reader, prim: dict, where: str) -> None:
    """Decode `prim`'s Draco data, if it has any, into reader's accessor cache."""
    ext = reader.dict_(prim.get("extensions", {}), f"{where} extensions").get(EXTENSION)
    if ext is None:
        return
    ext = reader.dict_(ext, f"{where} {EXTENSION}")
    ids = reader.dict_(ext.get("attributes"), f"{where} {EXTENSION} attributes")
    attrs = reader.dict_(prim.get("attributes"), f"{where} attributes")
    named = [attrs[n] for n in ids if n in attrs] + ([prim["indices"]] if "indices" in prim else [])
    try:
        import DracoPy
    except ImportError:
        if EXTENSION in reader.doc.get("extensionsRequired", []) or any(
            "bufferView" not in reader.item("accessors", a, "accessor") for a in named
        ):
            reader.fail(f"{where} is Draco-compressed ({EXTENSION}); install the draco extra: {INSTALL}")
        return  # only used, with uncompressed accessors beside it: read those
    view = reader.int_(ext.get("bufferView"), f"{where} {EXTENSION} bufferView")
    data, start, end, _ = reader.buffer_view(view)
    try:
        mesh = DracoPy.decode(data[start:end])
    except Exception as err:  # DracoPy raises its own and ValueError/RuntimeError for bad data
        reader.fail(f"{where}: the Draco data in bufferView {view} does not decode ({type(err).__name__}: {err})")
    if not isinstance(mesh, DracoPy.DracoMesh):
        reader.fail(f"{where}: the Draco data in bufferView {view} is a point cloud, not a triangle mesh")
    for name, uid in ids.items():
        if name not in attrs:
            reader.fail(f"{where}: {EXTENSION} names {name}, which the primitive's attributes lack")
        uid = reader.int_(uid, f"{where} {EXTENSION} attributes.{name}")
        att = mesh.get_attribute_by_unique_id(uid)
        if att is None:
            reader.fail(f"{where}: {name}'s Draco attribute id {uid} is not in bufferView {view}")
        reader._accessors[attrs[name]] = _as_accessor(reader, attrs[name], np.asarray(att["data"]), where, name)
    if "indices" not in prim:
        reader.fail(f"{where}: a Draco-compressed primitive needs an indices accessor ({EXTENSION})")
    faces = np.asarray(mesh.faces, dtype=np.int64).reshape(-1, 1)
    reader._accessors[prim["indices"]] = _checked(reader, prim["indices"], faces, where, "indices", 1)


def _as_accessor(reader, index: int, values: np.ndarray, where: str, name: str) -> np.ndarray:
    """The decoded values as Reader.accessor would give the accessor: float64, normalized
    integers mapped to floats as the accessor's componentType maps them, other integers int64."""
    acc = reader.item("accessors", index, "accessor")
    ncomp = _NCOMP.get(acc.get("type"), 0)
    values = values.reshape(len(values), -1)
    if values.dtype.kind == "f":
        out = values.astype(np.float64)
    elif acc.get("normalized", False) and acc.get("componentType") in _INTS:
        info = np.iinfo(np.dtype(_INTS[acc["componentType"]]))
        out = np.maximum(values.astype(np.float64) / info.max, -1.0)
    else:
        out = values.astype(np.int64)
    return _checked(reader, index, out, where, name, ncomp)


def _checked(reader, index: int, out: np.ndarray, where: str, name: str, ncomp: int) -> np.ndarray:
    count = reader.item("accessors", index, "accessor").get("count")
    if out.shape != (count, ncomp):
        reader.fail(
            f"{where}: Draco {name} decodes to {out.shape[0]} x {out.shape[1]} values, "
            f"accessor {index} says {count} x {ncomp}"
        )
    return out
