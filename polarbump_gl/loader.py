"""Loading meshes and their materials from files, with trimesh."""
from __future__ import annotations

import logging
import shlex
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError
from .material import Material
from .mesh import Mesh, merge
from .scene import Scene
from .textures import decode_normal_map, image_to_array, load_image, srgb_to_linear

log = logging.getLogger("polarbump_gl")

MESH_SUFFIXES = {".obj", ".ply", ".glb", ".gltf", ".off", ".stl"}


@dataclass
class MeshFile:
    """What a mesh file brought: the mesh, and the material fields it named."""

    mesh: Mesh
    normal_map: object = None  # a Path, a PIL image, or None
    base_color_map: object = None
    kd: float | None = None
    ks: float | None = None
    shininess: float | None = None


def _parse_mtl(obj_path: Path) -> dict:
    """The first material's normal map, base-colour map and constants from the OBJ's MTL."""
    found: dict = {}
    try:
        lines = obj_path.read_text(errors="replace").splitlines()
    except OSError:
        return found
    mtl_names = [ln.split(None, 1)[1].strip() for ln in lines if ln.startswith("mtllib ") and len(ln.split()) > 1]
    for name in mtl_names:
        mtl = obj_path.parent / name
        if not mtl.is_file():
            log.warning("%s: material library %s not found; rendering without it", obj_path, mtl)
            continue
        for ln in mtl.read_text(errors="replace").splitlines():
            parts = ln.strip().split(None, 1)
            if len(parts) < 2:
                continue
            key, rest = parts[0].lower(), parts[1]
            if key in ("norm", "map_kd"):
                tex = mtl.parent / shlex.split(rest)[-1]  # options such as -bm come first
                if tex.is_file():
                    found.setdefault("normal_map" if key == "norm" else "base_color_map", tex)
                else:
                    log.warning("%s: texture %s not found; rendering without it", mtl, tex)
            elif key in ("kd", "ks"):
                found.setdefault(key, float(np.mean([float(x) for x in rest.split()[:3]])))
            elif key == "ns":
                found.setdefault("shininess", float(rest.split()[0]))
    return found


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


def _to_mesh(tm, transform, name: str) -> Mesh:
    uv = getattr(tm.visual, "uv", None)
    if uv is None or len(uv) != len(tm.vertices):
        raise InputError(name, "mesh has no UV coordinates (normal mapping needs them)")
    if len(tm.faces) == 0:
        raise InputError(name, "mesh has no faces")
    pos = np.asarray(tm.vertices, dtype=np.float64)
    if not np.isfinite(pos).all():
        raise InputError(name, "NaN or Inf in vertex positions")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        normals = np.asarray(tm.vertex_normals, dtype=np.float64)  # from the file, else smooth
    mesh = Mesh(pos, normals, np.asarray(uv, dtype=np.float64), np.asarray(tm.faces), None, name)
    return mesh if np.allclose(transform, np.eye(4)) else mesh.transformed(transform)


def load_mesh_file(path) -> MeshFile:
    import trimesh

    p = Path(path)
    if not p.is_file():
        raise InputError(p, "no such file" if not p.exists() else "not a file")
    if p.suffix.lower() not in MESH_SUFFIXES:
        raise InputError(p, f"unsupported mesh format {p.suffix or '(no suffix)'}; "
                            f"use one of {', '.join(sorted(MESH_SUFFIXES))}")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            loaded = trimesh.load(p, process=False)  # maintain_order=True drops UVs in trimesh 4
    except InputError:
        raise
    except Exception as err:  # trimesh raises many kinds for a corrupt file
        raise InputError(p, f"cannot read mesh ({type(err).__name__}: {err})") from None
    geoms = _geometries(loaded)
    if not geoms:
        raise InputError(p, "file holds no triangle mesh")
    parts = []
    for tm, transform in geoms:
        try:
            parts.append(_to_mesh(tm, transform, str(p)))
        except InputError as err:
            raise InputError(p, err.problem) from None
    mesh = merge(parts, str(p))
    out = MeshFile(mesh)
    if p.suffix.lower() == ".obj":
        for key, value in _parse_mtl(p).items():
            setattr(out, key, value)
    else:
        _pbr_fields(geoms[0][0], out)
    return out


def _pbr_fields(tm, out: MeshFile) -> None:
    mat = getattr(tm.visual, "material", None)
    if mat is None:
        return
    out.normal_map = getattr(mat, "normalTexture", None)
    out.base_color_map = getattr(mat, "baseColorTexture", None)


def _texels(source, owner) -> np.ndarray:
    """A Path is read from disk; a PIL image (from a glTF) is converted in memory."""
    if isinstance(source, (str, Path)):
        return load_image(source)
    return image_to_array(source, f"{owner} (embedded image)")


def material_from(mf: MeshFile, normal_map=None, normal_scale: float = 1.0, normal_y: str = "up") -> Material:
    """The file's material, with the normal map overridden by `normal_map` when given."""
    source = normal_map if normal_map is not None else mf.normal_map
    mat = Material()
    if source is not None:
        label = source if isinstance(source, (str, Path)) else f"{mf.mesh.name} (embedded normal map)"
        mat.normal_map = decode_normal_map(_texels(source, mf.mesh.name), label, normal_scale, normal_y == "up")
    else:
        log.warning("%s: no normal map; shading with the geometric normals only", mf.mesh.name)
    if mf.base_color_map is not None:
        mat.base_color_map = srgb_to_linear(_texels(mf.base_color_map, mf.mesh.name)[:, :, :3]).astype(np.float32)
    for key in ("kd", "ks", "shininess"):
        if getattr(mf, key) is not None:
            setattr(mat, key, getattr(mf, key))
    return mat


def scene_from_file(path, normal_map=None, normal_scale: float = 1.0, normal_y: str = "up",
                    name: str | None = None) -> Scene:
    mf = load_mesh_file(path)
    mat = material_from(mf, normal_map, normal_scale, normal_y)
    return Scene(mf.mesh, mat, name=name or Path(path).stem)
