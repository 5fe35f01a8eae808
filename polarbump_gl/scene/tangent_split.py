"""The mesh every consumer draws: vertices split where MikkTSpace gives one vertex's corners
different frames, so that one tangent per vertex is exact.

A Scene's `mesh` passes through split_for_tangents on first read, so the renderer, the float64
reference and every method that reads tangents read the same split mesh and the same per-vertex
tangents; a method that reads none draws the mesh as given (Scene.for_method), and builds none. A mesh
with supplied tangents, or whose corners agree at every vertex (most meshes), is returned
as it is. Split copies are appended after the original vertices; the faces keep their order.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from polarbump_gl import budget
from polarbump_gl.equal_rows import row_groups
from polarbump_gl.progress import Stage
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.mikktspace import CornerTangents, corner_tangents
from polarbump_gl.vectors import any_perpendicular, unit_rows

TANGENTS = "tangents"  # Mesh.derived key of the generated per-vertex tangents (geometry/tangents.py)
_SPLIT = "tangent_split"


def mesh_corner_tangents(mesh: Mesh) -> CornerTangents:
    """MikkTSpace per corner of the mesh (computed once per Mesh)."""
    return mesh.derived("corner_tangents", lambda m: corner_tangents(m.positions, m.normals, m.uvs, m.indices))


def split_for_tangents(mesh: Mesh) -> Mesh:
    """The mesh, or a copy with vertices split where its corners' MikkTSpace frames differ;
    either way its per-vertex generated tangents are cached with it (Mesh.derived). The cache
    holds None for "the mesh itself": a mesh referring to itself would be a reference cycle,
    and the renderer frees a mesh's GL objects when its last reference goes."""
    if mesh.tangents is not None:
        return mesh
    return mesh.derived(_SPLIT, _split) or mesh


def tangent_bytes(vertices: int, faces: int) -> int:
    """The peak of generating a mesh's tangents (corner frames, the split, the per-vertex gather):
    473-476 B per face measured with tracemalloc on grids and spheres of 7k to 2M faces, 360 on
    the 977k-face grid since the grouping's int32 ids and chunked steps (lab/mikk_memory.py); an
    upper bound with room for the vertex arrays a split copies."""
    return 560 * faces + 64 * vertices


def _split(mesh: Mesh) -> Mesh | None:
    budget.check(
        f"tangents for {len(mesh.indices)} faces", tangent_bytes(len(mesh.positions), len(mesh.indices)), mesh.name
    )
    with Stage(f"tangents for {Path(mesh.name).name}"):  # a line on a terminal only if it is slow
        ct = mesh_corner_tangents(mesh)
    vtx = mesh.indices.reshape(-1)
    frame = ct.frame.reshape(-1)
    nv = len(mesh.positions)
    rep = np.full(nv, -2, np.int64)
    rep[vtx] = frame
    differ = frame != rep[vtx]
    if not differ.any():
        mesh.derived(TANGENTS, lambda m: _vertex_tangents(m, ct))
        return None
    bad_vertex = np.zeros(nv, bool)
    bad_vertex[vtx[differ]] = True
    sub = np.flatnonzero(bad_vertex[vtx])  # every corner of a vertex that splits
    grp, first = row_groups(np.column_stack([vtx[sub], frame[sub]]))
    first_corner = sub[first]
    gv = vtx[first_corner]
    order = np.lexsort((first_corner, gv))
    keeps = np.r_[True, gv[order][1:] != gv[order][:-1]]  # the vertex's first frame keeps its index
    new_id = np.empty(len(first), np.int64)
    new_id[order[keeps]] = gv[order[keeps]]
    extra = order[~keeps]
    extra = extra[np.argsort(first_corner[extra], kind="stable")]  # appended in corner order
    new_id[extra] = nv + np.arange(len(extra))
    idx = vtx.copy()
    idx[sub] = new_id[grp]
    src = np.concatenate([np.arange(nv), gv[extra]])
    base_uvs = None if mesh.base_uvs is None else mesh.base_uvs[src]
    out = Mesh(
        mesh.positions[src],
        mesh.normals[src],
        mesh.uvs[src],
        idx.reshape(-1, 3),
        None,
        mesh.name,
        mesh.face_materials,
        base_uvs,
    )
    out.derived("corner_tangents", lambda m: ct)  # the same corners, the same frames
    out.derived(TANGENTS, lambda m: _vertex_tangents(m, ct))
    out.derived(_SPLIT, lambda m: None)  # already split: itself
    return out


def _vertex_tangents(mesh: Mesh, ct: CornerTangents) -> np.ndarray:
    """(V, 4) per vertex: its corners' frame (all equal on a split mesh; a vertex that would
    need a split gets one of its corners'); an unused vertex the fallback, w = +1."""
    vtx = mesh.indices.reshape(-1)
    corner = np.full(len(mesh.positions), -1, np.int64)
    corner[vtx] = np.arange(len(vtx))  # one corner per vertex: a gather, cheaper than scattering all
    unused = corner < 0
    pick = np.where(unused, 0, corner)
    out = np.empty((len(pick), 4))  # gathered column by column: no (3F, 4) copy of every corner
    out[:, :3] = np.take(ct.tangent.reshape(-1, 3), pick, axis=0)
    out[:, 3] = np.take(ct.w.reshape(-1), pick)
    if unused.any():
        out[unused, :3] = any_perpendicular(unit_rows(mesh.normals[unused], 0.0)[0])
        out[unused, 3] = 1.0
    return out


def vertex_tangents(mesh: Mesh) -> np.ndarray:
    """(V, 4) generated per-vertex tangents of `mesh` (exact where split_for_tangents left it)."""
    return mesh.derived(TANGENTS, lambda m: _vertex_tangents(m, mesh_corner_tangents(m)))
