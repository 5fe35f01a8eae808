"""Loading meshes and their materials from files.

glTF/GLB goes through our own reader (gltf/reader.py, gltf/mesh.py), which keeps TANGENT,
normalTexture.scale and texCoord, doubleSided, node transforms and every primitive. OBJ goes through our
reader (obj/load.py: obj/reader.py, trimesh where it declines), PLY, OFF and STL through trimesh
(trimesh_meshes.py); the MTL is parsed by obj/mtl.py (norm,
map_normal, map_Bump/bump with -bm, map_Kd, Kd/Ks/Ns), and without vn the normals follow the
smoothing groups (obj/smoothing_groups.py), paths relative to the MTL file. Several materials
in one file become Mesh.face_materials plus Scene.extra_materials. See docs/conventions.md.

Every parser hands its MeshFile to sources.checked, the one place that checks the mesh
arrays whatever read them; materials.py decodes the images.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import check_input
from polarbump_gl.formats.maps.kind import looks_like_normal_map
from polarbump_gl.formats.materials import material_from, override_normal_map
from polarbump_gl.formats.obj.mtl import parse_mtl, parse_texture_statement
from polarbump_gl.formats.sources import MaterialSource, MeshFile, checked
from polarbump_gl.formats.trimesh_meshes import load_trimesh
from polarbump_gl.progress import Stage
from polarbump_gl.scene.light import MAX_LIGHTS
from polarbump_gl.scene.scene import Scene

__all__ = [
    "MESH_SUFFIXES",
    "MaterialSource",
    "MeshFile",
    "load_mesh_file",
    "mesh_formats",
    "looks_like_normal_map",
    "material_from",
    "override_normal_map",
    "parse_mtl",
    "parse_texture_statement",
    "scene_from_file",
]

log = logging.getLogger("polarbump_gl")

# The one list of mesh formats: the reader dispatches on it, --help and the error quote it.
MESH_SUFFIXES = (".glb", ".gltf", ".obj", ".ply", ".off", ".stl")


def mesh_formats() -> str:
    return ", ".join(MESH_SUFFIXES)


def load_mesh_file(path: str | os.PathLike[str], smooth_normals: bool = False) -> MeshFile:
    """smooth_normals: an OBJ without vn is smoothed by position, whatever its `s` lines say."""
    p = Path(path)
    check_input(p, "mesh file")  # first: a folder or a device is named as what it is, whatever its name
    if p.suffix.lower() not in MESH_SUFFIXES:
        raise InputError(p, f"unsupported mesh format {p.suffix or '(no suffix)'}; use one of {mesh_formats()}")
    with Stage(f"reading {p.name}"):  # a line on a terminal if it takes over a second
        if p.suffix.lower() in (".glb", ".gltf"):
            from polarbump_gl.formats.gltf.mesh import load_gltf  # here: the OBJ/PLY path does not load it

            return checked(load_gltf(p), p)
        if p.suffix.lower() == ".obj":
            from polarbump_gl.formats.obj.load import load_obj

            return checked(load_obj(p, smooth_normals), p)
        return checked(load_trimesh(p, smooth_normals), p)


def scene_from_file(
    path: str | os.PathLike[str],
    normal_map: str | os.PathLike[str] | None = None,
    normal_scale: float = 1.0,
    normal_y: str = "up",
    name: str | None = None,
    height_map: str | os.PathLike[str] | None = None,
    bump_strength: float | None = None,
    bump_kind: str | None = None,
    smooth_normals: bool = False,
) -> Scene:
    mf = load_mesh_file(path, smooth_normals)
    override = override_normal_map(normal_map, normal_scale, normal_y, height_map, bump_strength)
    mats = [
        material_from(src, mf.mesh.name, override, normal_scale, normal_y, bump_strength, bump_kind)
        for src in mf.materials
    ]
    if all(m.normal_map is None for m in mats):
        log.warning("%s: no normal map; shading with the geometric normals only", mf.mesh.name)
    elif mf.flat_faces:
        log.warning(
            "%s: no vn, and %d of %d triangles in no smoothing group (`s`): shaded flat, as OBJ defines; "
            "a normal map is usually baked on the smooth surface: --smooth-normals (batch key smooth-normals) "
            "smooths by position",
            mf.mesh.name,
            mf.flat_faces,
            len(mf.mesh.indices),
        )
    if len(mf.lights) > MAX_LIGHTS:
        raise InputError(path, f"{len(mf.lights)} KHR_lights_punctual lights; one pass draws at most {MAX_LIGHTS}")
    return Scene(
        mf.mesh, mats[0], name=name or Path(path).stem, extra_materials=tuple(mats[1:]), lights=tuple(mf.lights)
    )
