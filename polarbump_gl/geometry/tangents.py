"""Per-vertex tangents: supplied by the file, or generated as MikkTSpace generates them.

The algorithm is in scene/mikktspace.py (per corner) and scene/tangent_split.py (the vertex
split that makes one tangent per vertex exact); it lives beside Mesh because Scene applies
the split to every mesh it holds (geometry may use scene, not the other way round).
T points along +u, B = w * cross(N, T) points along +v, w = -1 on mirrored UV islands.
"""

from __future__ import annotations

import numpy as np

from polarbump_gl.scene.mesh import Mesh, scatter_add
from polarbump_gl.scene.tangent_split import vertex_tangents

FACES_PER_STEP = 1 << 16  # faces per step of uv_orientation: bounded temporaries


def compute_tangents(mesh: Mesh) -> np.ndarray:
    """(V, 4) float64 generated tangents: xyz unit and orthogonal to the vertex normal, w = +-1.
    Exact per corner on a mesh that split_for_tangents returned (every Scene's mesh); on
    another mesh a vertex whose corners need different frames gets one of them."""
    return vertex_tangents(mesh)


def uv_orientation(mesh: Mesh) -> np.ndarray:
    """(V,) +-1 (0 if undefined): the sign of the UV-area sum of the vertex's faces. With a
    consistent 3D winding it tells a mirrored UV island (-1) from a plain one (+1)."""
    side = np.zeros(len(mesh.positions))
    for s in range(0, len(mesh.indices), FACES_PER_STEP):
        idx = mesh.indices[s : s + FACES_PER_STEP]
        t = mesh.uvs[idx]
        d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
        scatter_add(idx, d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1], len(mesh.positions), out=side[:, None])
    return np.sign(side)


def tangents_for(mesh: Mesh) -> np.ndarray:
    """Supplied tangents when the mesh has them, generated ones otherwise (computed once per
    mesh: the reference, tbn's buffer and polar-twist's twist all ask for them)."""
    return mesh.tangents if mesh.tangents is not None else vertex_tangents(mesh)
