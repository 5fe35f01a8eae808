"""Per-vertex tangents from UVs, in the MikkTSpace conventions.

T points along +u, B = w * cross(N, T) points along +v, and w = -1 on mirrored UV islands.
Each face's UV-derived tangent and bitangent directions are accumulated at its corners,
weighted by the corner angle (as MikkTSpace does), then T is orthogonalised against N.

Vertices that share position, normal and UV orientation and whose UVs differ by whole tiles
are welded
before accumulation: with GL_REPEAT they address the same texel, so the mapping is
continuous across such a seam (a UV sphere's u = 0 | 1 seam), and a one-sided tangent
there would be off by half a cell.

Fallbacks, so that T is always finite, unit length and orthogonal to N:
- a face whose UV triangle has (near) zero area contributes nothing;
- a vertex left with no tangent direction but a bitangent one gets T = cross(B, N);
- a vertex with neither gets T = the world axis least aligned with N, projected, w = +1.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from polarbump_gl import budget
from polarbump_gl.geometry.rows import row_groups
from polarbump_gl.progress import Stage
from polarbump_gl.scene.mesh import Mesh, scatter_add
from polarbump_gl.vectors import any_perpendicular, dot3, unit_rows


def _corner_angles(p: np.ndarray) -> np.ndarray:
    """(F, 3) interior angle at each corner of each triangle; 0 for degenerate corners."""
    # The three unit edges serve all three corners: unit(-e) = -unit(e) and (-a).(-b) = a.b
    # exactly, so this is bit for bit the per-corner form with half the normalisations.
    u01 = unit_rows(p[:, 1] - p[:, 0], 0.0)[0]
    u02 = unit_rows(p[:, 2] - p[:, 0], 0.0)[0]
    u12 = unit_rows(p[:, 2] - p[:, 1], 0.0)[0]
    ang = np.empty(p.shape[:2])
    ang[:, 0] = np.arccos(np.clip(dot3(u01, u02), -1.0, 1.0))
    ang[:, 1] = np.arccos(np.clip(dot3(u12, -u01), -1.0, 1.0))
    ang[:, 2] = np.arccos(np.clip(dot3(-u02, -u12), -1.0, 1.0))
    return ang


def face_tangent_dirs(positions, uvs, indices, p=None):
    """Unit +u and +v directions per face, and a mask of faces with a usable UV triangle
    (p: positions[indices], when the caller has it already)."""
    p, t = positions[indices] if p is None else p, uvs[indices]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    uv_scale = np.maximum(np.abs(d1).max(axis=1), np.abs(d2).max(axis=1)) ** 2
    ok = np.abs(det) > 1e-12 * np.maximum(uv_scale, 1e-300)
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)[:, None]
    sdir = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * inv
    tdir = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * inv
    sdir, ok_s = unit_rows(sdir, 0.0)
    tdir, ok_t = unit_rows(tdir, 0.0)
    return sdir, tdir, ok & ok_s & ok_t


FACES_PER_STEP = 1 << 16  # faces per accumulation step: the (F, 3, 3) temporaries stay small


def tangent_bytes(vertices: int, faces: int) -> int:
    """compute_tangents' peak: per vertex the weld keys, groups and accumulators (measured 144 B
    at 1M vertices), per face of one step its (F, 3, 3) temporaries (measured 270 B): upper bounds."""
    return 200 * vertices + 320 * min(faces, FACES_PER_STEP)


def compute_tangents(mesh: Mesh) -> np.ndarray:
    """(V, 4) float64 tangents: xyz unit and orthogonal to the vertex normal, w = +-1.
    Faces are accumulated FACES_PER_STEP at a time (linear time, bounded temporaries)."""
    pos, nrm = mesh.positions, mesh.normals
    budget.check(f"tangents for {len(pos)} vertices", tangent_bytes(len(pos), len(mesh.indices)), mesh.name)
    group = weld_groups(mesh, uv_orientation(mesh))
    count = int(group.max()) + 1
    acc_t, acc_b = np.zeros((count, 3)), np.zeros((count, 3))
    for s in range(0, len(mesh.indices), FACES_PER_STEP):
        idx = mesh.indices[s : s + FACES_PER_STEP]
        p = pos[idx]
        sdir, tdir, ok = face_tangent_dirs(pos, mesh.uvs, idx, p)
        weight = _corner_angles(p) * ok[:, None]
        gidx = group[idx]
        scatter_add(gidx, sdir, count, weight, out=acc_t)
        scatter_add(gidx, tdir, count, weight, out=acc_b)
    out = np.empty((len(pos), 4))
    for s in range(0, len(pos), FACES_PER_STEP):  # per vertex: the same values, bounded temporaries
        g = group[s : s + FACES_PER_STEP]
        out[s : s + len(g)] = orthonormal_tangents(nrm[s : s + len(g)], acc_t[g], acc_b[g])
    return out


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


def weld_groups(mesh: Mesh, orientation: np.ndarray) -> np.ndarray:
    """(V,) group id: equal position, normal and UV orientation, and UVs equal modulo whole
    tiles. The orientation keeps a mirror seam's two islands apart, as MikkTSpace does."""
    scale = max(float(np.abs(mesh.positions).max()), 1e-30)
    frac = np.mod(mesh.uvs, 1.0)
    frac = np.where(frac > 1.0 - 1e-7, 0.0, frac)  # 0.9999999 and 0.0 are the same tile edge
    key = np.empty((len(mesh.positions), 9), np.int64)  # filled column block by block: no float64 copy
    key[:, 0:3] = np.rint(mesh.positions / scale * 1e7)
    key[:, 3:6] = np.rint(mesh.normals * 1e6)
    key[:, 6:8] = np.rint(frac * 1e6)
    key[:, 8] = orientation
    return row_groups(key)[0]


def orthonormal_tangents(nrm: np.ndarray, acc_t: np.ndarray, acc_b: np.ndarray) -> np.ndarray:
    """Gram-Schmidt T against N, handedness from the accumulated bitangent, with fallbacks."""
    eps = 1e-9
    t, ok_t = unit_rows(acc_t - nrm * dot3(nrm, acc_t)[:, None], eps)
    b, ok_b = unit_rows(acc_b - nrm * dot3(nrm, acc_b)[:, None], eps)
    # fallbacks only where they are taken (row by row the same values as computing them all)
    use_b = ~ok_t & ok_b
    t[use_b] = unit_rows(np.cross(b[use_b], nrm[use_b]), 0.0)[0]
    use_axis = ~ok_t & ~ok_b
    t[use_axis] = any_perpendicular(nrm[use_axis])  # the same fallback tbn_pars.glsl takes per fragment
    w = np.sign(dot3(np.cross(nrm, t), b))
    w = np.where(ok_b & (w != 0), w, 1.0)
    return np.column_stack([t, w])


def tangents_for(mesh: Mesh) -> np.ndarray:
    """Supplied tangents when the mesh has them, generated ones otherwise (computed once per
    mesh: the reference, tbn's buffer and polar-twist's twist all ask for them)."""
    if mesh.tangents is not None:
        return mesh.tangents
    return mesh.derived("tangents", lambda m: _timed(f"tangents for {Path(m.name).name}", compute_tangents, m))


def _timed(label: str, fn, *args):
    with Stage(label):
        return fn(*args)
