"""PLY, OFF and STL, and the OBJ files our reader (obj/reader.py) declines, through trimesh: the
file is read here (bounded, a regular file only) and handed over as bytes, with a resolver that
gives trimesh the MTL libraries and nothing else (our own MTL reader, obj/mtl.py, decodes the
textures)."""

from __future__ import annotations

import io
import warnings
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import MAX_INPUT_BYTES, is_regular, read_input
from polarbump_gl.formats.obj.face_index import bad_face_index
from polarbump_gl.formats.obj.mtl import obj_materials, obj_statements
from polarbump_gl.formats.obj.smoothing_groups import flat_face_count, group_normals, smoothing_group
from polarbump_gl.formats.obj.text import obj_content
from polarbump_gl.formats.sources import MaterialSource, MeshFile
from polarbump_gl.scene.mesh import Mesh, angle_weighted_normals, merge


def _resolver(folder: Path):
    import trimesh.resolvers

    class MtlOnly(trimesh.resolvers.FilePathResolver):
        def get(self, name):
            path = Path(self.parent) / name
            if path.suffix.lower() != ".mtl" or not is_regular(path) or path.stat().st_size > MAX_INPUT_BYTES:
                raise FileNotFoundError(name)  # trimesh logs it at debug level and goes on
            return super().get(name)

    return MtlOnly(str(folder / "x"))


def _geometries(loaded):
    """(trimesh.Trimesh, 4x4 world transform) pairs, node transforms applied for a Scene."""
    import trimesh

    if isinstance(loaded, trimesh.Trimesh):
        return [(loaded, np.eye(4))]
    if isinstance(loaded, trimesh.Scene):
        out = []
        for node in loaded.graph.nodes_geometry:
            transform, geom_name = loaded.graph[node]
            geom = loaded.geometry[geom_name]
            if isinstance(geom, trimesh.Trimesh):
                out.append((geom, np.asarray(transform, dtype=np.float64)))
        return out
    return []


def _to_mesh(tm, transform, name: str, smooth_group: int | None = None) -> tuple[Mesh, int]:
    """The Mesh, and how many of its faces are flat by the OBJ rule (smooth_group: for an OBJ,
    0 = no smoothing group in the file, else every face in one; None: not an OBJ)."""
    uv = getattr(tm.visual, "uv", None)
    if uv is None or len(uv) != len(tm.vertices):
        raise InputError(name, "mesh has no UV coordinates (normal mapping needs them)")
    uv = np.asarray(uv, dtype=np.float64)
    if uv.ndim != 2 or uv.shape[1] < 2:
        raise InputError(name, f"texture coordinates have shape {uv.shape}; expected (vertices, 2)")
    uv = uv[:, :2]  # an OBJ vt may carry a third (w) coordinate
    if len(tm.faces) == 0:
        raise InputError(name, "mesh has no faces")
    pos = np.asarray(tm.vertices, dtype=np.float64)
    faces = np.asarray(tm.faces)
    if pos.ndim != 2 or pos.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3:
        raise InputError(
            name, f"expected 3-D vertices and triangles, got arrays of shape {pos.shape} and {faces.shape}"
        )
    if not np.isfinite(pos).all():
        raise InputError(name, "NaN or Inf in vertex positions")
    flat = 0
    normals: np.ndarray | None
    if "vertex_normals" in tm._cache:  # from the file
        normals = np.asarray(tm.vertex_normals, dtype=np.float64)
    elif smooth_group is not None:  # an OBJ without vn: the smoothing-group rule, one group for all
        groups = np.full(len(faces), smooth_group, np.int64)
        pos, uv, normals, faces = group_normals(pos, uv, faces, groups)
        flat = flat_face_count(groups)
    else:  # trimesh's formula, vectorised: its own falls back to a Python loop without scipy
        normals = angle_weighted_normals(pos, faces)
    if normals.shape != pos.shape:
        normals = None  # the file's normals do not match its vertices: Mesh computes smooth ones
    mesh = Mesh(pos, normals, uv, faces, None, name)  # type: ignore[arg-type]  # None: Mesh makes smooth normals
    return (mesh if np.allclose(transform, np.eye(4)) else mesh.transformed(transform)), flat


def _check_ply_indices(loaded, p: Path) -> None:
    """PLY has no relative indices, but trimesh wraps a negative one Python-style (-1 = the
    last vertex) and loads the file; reject it, as an index past the end is (hard case 11)."""
    raw = (getattr(loaded, "metadata", None) or {}).get("_ply_raw") or {}
    faces, nv = raw.get("face", {}).get("data", {}), raw.get("vertex", {}).get("length")
    # ASCII PLY gives a dict of arrays, binary PLY one structured array (count f0, indices f1)
    names = faces.dtype.names or () if isinstance(faces, np.ndarray) else tuple(faces)
    for key in ("vertex_indices", "vertex_index"):
        if key in names and nv is not None:
            arr = faces[key]
            if arr.dtype.names:
                arr = arr[arr.dtype.names[-1]]
            if arr.dtype == object:
                parts = [np.ravel(f) for f in arr]
                idx = np.concatenate(parts) if parts else np.zeros(0, np.int64)
            else:
                idx = np.ravel(arr)
            bad = idx[(idx < 0) | (idx >= nv)]
            if bad.size:
                raise InputError(p, f"face index {int(bad[0])} out of range for {nv} vertices")


def _obj_text(p: Path, data: bytes) -> str:
    text, bad = obj_content(data)  # a BOM, trailing NULs and blanks, CRLF: not content
    if bad is not None:
        raise InputError(p, f"holds binary data; an OBJ file is text (byte 0x{data[bad]:02x} at offset {bad})")
    data = text
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")  # every byte is a character; OBJ keywords are ASCII


def _smooth_group(text: str | None, smooth_all: bool) -> int | None:
    """The one group every face of an OBJ left to trimesh gets (trimesh keeps no face's `s`):
    1 if the file smooths anything or smooth_all, else 0 (flat, the OBJ default)."""
    if text is None:
        return None
    if smooth_all:
        return 1
    return int(any(smoothing_group(ln.split(None, 1)[1]) for ln in text.splitlines() if ln.startswith("s ")))


def load_trimesh(p: Path, smooth_normals: bool = False) -> MeshFile:
    """`p` has passed files.check_input (a regular file within the size limit). smooth_normals:
    an OBJ without vn is smoothed by position, its smoothing groups aside."""
    import trimesh

    data = read_input(p, "mesh file")
    kind = p.suffix.lower().lstrip(".")
    text = _obj_text(p, data) if kind == "obj" else None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            stream = io.BytesIO(text.encode("utf-8") if text is not None else data)
            # maintain_order=True drops UVs in trimesh 4
            loaded = trimesh.load(stream, file_type=kind, resolver=_resolver(p.parent), process=False)
    except IndexError as err:  # trimesh indexes the vertex arrays with the file's face indices
        where = bad_face_index(text) if text is not None else None  # the line and index as the file counts
        raise InputError(p, where or f"a face index is out of range ({err})") from None
    except (MemoryError, RecursionError) as err:
        raise InputError(
            p, f"cannot read mesh: the file describes more than fits in memory ({type(err).__name__})"
        ) from None
    except Exception as err:  # trimesh raises many kinds for a corrupt file
        raise InputError(p, f"cannot read mesh ({type(err).__name__}: {err})") from None
    _check_ply_indices(loaded, p)
    geoms = _geometries(loaded)
    if not geoms:
        raise InputError(p, "file holds no triangle mesh")
    sources, used = obj_materials(p, *obj_statements(text)) if text is not None else ({}, [])
    parts, flat, group = [], 0, _smooth_group(text, smooth_normals)
    for tm, transform in geoms:
        try:
            mesh, n_flat = _to_mesh(tm, transform, str(p), group)
        except InputError as err:  # trimesh drops UVs an index points past: say so where it is
            where = bad_face_index(text) if text is not None else None
            raise InputError(p, where or err.problem) from None
        parts.append((mesh, getattr(getattr(tm.visual, "material", None), "name", None)))
        flat += n_flat
    return mesh_file(p, parts, sources, used, flat)


def mesh_file(p: Path, parts: list, sources: dict, used: list[str], flat_faces: int = 0) -> MeshFile:
    """(Mesh, material name) parts in `usemtl` order, merged, with their materials."""
    order = used + [n for n in sources if n not in used]
    keyed = [(order.index(name) if name in order else len(order), name, mesh) for mesh, name in parts]
    keyed.sort(key=lambda k: k[0])
    names = list(dict.fromkeys(name for _, name, _ in keyed))
    if len(names) == 1 and names[0] not in sources and sources:
        mats = [next(iter(sources.values()))]  # no usemtl (or an unknown one): the MTL's first
    else:
        mats = [sources.get(n) or MaterialSource(n or "material") for n in names]
    parts = []
    for _, name, mesh in keyed:
        if len(names) > 1:
            mesh.face_materials = np.full(len(mesh.indices), names.index(name), np.int64)
        parts.append(mesh)
    return MeshFile(merge(parts, str(p)), mats, flat_faces)
