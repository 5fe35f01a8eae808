"""Loading meshes and their materials from files.

glTF/GLB goes through our own reader (gltf.py, gltf_mesh.py), which keeps TANGENT,
normalTexture.scale and texCoord, doubleSided, node transforms and every primitive. OBJ, PLY,
OFF and STL go through trimesh (trimesh_load.py); for OBJ the MTL is parsed by mtl.py (norm,
map_Bump/bump with -bm, map_Kd, Kd/Ks/Ns), paths relative to the MTL file. Several materials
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
from polarbump_gl.formats.materials import looks_like_normal_map, material_from, override_normal_map
from polarbump_gl.formats.mtl import parse_mtl, parse_texture_statement
from polarbump_gl.formats.sources import MaterialSource, MeshFile, checked
from polarbump_gl.formats.trimesh_load import load_trimesh
from polarbump_gl.progress import Stage
from polarbump_gl.scene.scene import Scene

__all__ = [
    "MESH_SUFFIXES",
    "MaterialSource",
    "MeshFile",
    "load_mesh_file",
    "looks_like_normal_map",
    "material_from",
    "override_normal_map",
    "parse_mtl",
    "parse_texture_statement",
    "scene_from_file",
]

log = logging.getLogger("polarbump_gl")

MESH_SUFFIXES = {".obj", ".ply", ".glb", ".gltf", ".off", ".stl"}


def load_mesh_file(path) -> MeshFile:
    p = Path(path)
    if p.suffix.lower() not in MESH_SUFFIXES:
        raise InputError(
            p, f"unsupported mesh format {p.suffix or '(no suffix)'}; use one of {', '.join(sorted(MESH_SUFFIXES))}"
        )
    check_input(p, "mesh file")
    with Stage(f"reading {p.name}"):  # a line on a terminal if it takes over a second
        if p.suffix.lower() in (".glb", ".gltf"):
            from polarbump_gl.formats.gltf_mesh import load_gltf  # here: the OBJ/PLY path does not load it

            return checked(load_gltf(p), p)
        return checked(load_trimesh(p), p)


def scene_from_file(
    path: str | os.PathLike,
    normal_map: str | os.PathLike | None = None,
    normal_scale: float = 1.0,
    normal_y: str = "up",
    name: str | None = None,
    height_map: str | os.PathLike | None = None,
    bump_strength: float | None = None,
    bump_kind: str | None = None,
) -> Scene:
    mf = load_mesh_file(path)
    override = override_normal_map(normal_map, normal_scale, normal_y, height_map, bump_strength)
    mats = [
        material_from(src, mf.mesh.name, override, normal_scale, normal_y, bump_strength, bump_kind)
        for src in mf.materials
    ]
    if all(m.normal_map is None for m in mats):
        log.warning("%s: no normal map; shading with the geometric normals only", mf.mesh.name)
    return Scene(mf.mesh, mats[0], name=name or Path(path).stem, extra_materials=tuple(mats[1:]))
