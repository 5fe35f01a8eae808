"""An OBJ file as a MeshFile: our reader (reader.py) at NumPy speed, trimesh where it declines the
file (trimesh_meshes.py: faces past triangles and quads, and the rest reader.py says None to)."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.formats.obj.mtl import obj_materials
from polarbump_gl.formats.obj.reader import read_obj
from polarbump_gl.formats.sources import MeshFile
from polarbump_gl.formats.trimesh_meshes import load_trimesh, mesh_file
from polarbump_gl.scene.mesh import Mesh


def load_obj(p: Path, smooth_normals: bool = False) -> MeshFile:
    """`p` has passed files.check_input. smooth_normals: without vn, smoothed by position."""
    fast = read_obj(p, smooth_normals)
    if fast is None:
        return load_trimesh(p, smooth_normals)
    sources, used = obj_materials(p, fast.used, fast.mtllibs)
    parts = [(Mesh(o.positions, o.normals, o.uvs, o.indices, None, str(p)), o.material) for o in fast.parts]
    # a name the MTL does not define gets trimesh's default material name, as before
    parts = [(m, n if n in sources else "material_0") for m, n in parts]
    return mesh_file(p, parts, sources, used, sum(o.flat_faces for o in fast.parts))
