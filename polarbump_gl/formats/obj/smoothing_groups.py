"""Vertex normals for an OBJ without `vn`, as the format defines them: by smoothing group.

A face in smoothing group N > 0 (`s N`) is smooth with every face of group N that shares a
position with it, whatever their texture coordinates: a UV seam is not a crease. A face in
no group (no `s` line above it, `s off` or `s 0`) is flat. Normals are trimesh's corner-angle
weighting (scene.mesh.angle_weighted_normals) over the faces of one (position, group).
`smooth_all` puts every face in one group: smooth by position (--smooth-normals).

Vertices are split where a vertex's corners get different normals: one vertex per
(vertex, position-and-group) of a smooth corner, one per corner of a flat face.
"""

from __future__ import annotations

import numpy as np

from polarbump_gl.equal_rows import row_groups
from polarbump_gl.scene.mesh import angle_weighted_normals


def position_ids(positions: np.ndarray) -> np.ndarray:
    """One id per distinct position value (exact float64 equality; -0.0 equals 0.0)."""
    return row_groups((np.asarray(positions, np.float64) + 0.0).view(np.int64))[0]


def group_normals(positions: np.ndarray, uvs: np.ndarray, faces: np.ndarray, groups: np.ndarray):
    """(positions, uvs, normals, faces): the mesh with its vertices split by normal.
    groups: (F,) smoothing group per triangle, 0 = flat. Keys are single int64s, so each
    grouping is one 1-D sort (np.unique), the fastest of those measured."""
    corners = faces.reshape(-1).astype(np.int64)
    g = np.repeat(np.asarray(groups, np.int64), 3)
    flat = g <= 0
    pos_of = position_ids(positions)[corners]
    # a smooth corner's bucket is its (position, group); a flat corner is a bucket of its own
    span = int(g.max(initial=0)) + 1
    key = np.where(flat, -1 - np.arange(len(corners)), pos_of * span + g)
    _, first, bucket = np.unique(key, return_index=True, return_inverse=True)
    bucket = bucket.reshape(-1)
    normals = angle_weighted_normals(positions[corners[first]], bucket.reshape(-1, 3))
    _, vfirst, vert = np.unique(corners * len(first) + bucket, return_index=True, return_inverse=True)
    order = np.argsort(vfirst, kind="stable")  # new vertices in order of first use
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    src = corners[vfirst[order]]
    return positions[src], uvs[src], normals[bucket[vfirst[order]]], rank[vert.reshape(-1)].reshape(-1, 3)


def smoothing_group(rest: str) -> int:
    """The group of `s REST`: N for `s N`; 0 (no group) for `s off` and anything not a number."""
    try:
        return max(int(rest), 0)
    except ValueError:
        return 0


def flat_face_count(groups: np.ndarray) -> int:
    return int(np.count_nonzero(np.asarray(groups) <= 0))
