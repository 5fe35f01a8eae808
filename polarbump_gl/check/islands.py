"""UV islands, UV seams and mirrored islands of a mesh, and an island's texels.

An island is a set of faces joined through edges whose two corners agree in position and UV on
both faces. A seam is an edge that two faces share in position but not in UV. An island is
mirrored where MikkTSpace gives it w = -1 (its UV triangles wound against the surface's)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from polarbump_gl.scene.mesh import Mesh

_EDGES = ((0, 1), (1, 2), (2, 0))
_BOXES = (2, 4, 8, 16, 32)  # triangles whose cell box is at most this wide are rasterised together
_CELLS = 1 << 22  # cells of them at a time: float64 arrays of 32 MiB


@dataclass
class Layout:
    face_island: np.ndarray  # (F,) island id, 0 .. islands - 1
    islands: int
    seams: np.ndarray  # (S, 4): face1, corner a on face1, face2, ... as (f1, k1, f2, k2): edge k of each face
    seam_flip: np.ndarray  # (S,) True when face2's edge runs the other way


def _ids(keys: np.ndarray) -> np.ndarray:
    """Each row's rank among the distinct rows of keys (N, K), in lexicographic order: what
    np.unique(keys, axis=0, return_inverse=True) gives, by a lexsort of the columns (4x faster
    on 2M-triangle meshes: np.unique sorts the rows as structured records)."""
    order = np.lexsort(keys.T[::-1])
    s = keys[order]
    new = np.ones(len(s), dtype=bool)
    new[1:] = (s[1:] != s[:-1]).any(axis=1)
    ids = np.empty(len(s), dtype=np.int64)
    ids[order] = np.cumsum(new) - 1
    return ids


def _components(n: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Connected components of n nodes joined by edges (a, b): labels 0 .. k - 1."""
    label = np.arange(n)
    while True:  # min-label propagation with pointer jumping: a few passes on real meshes
        low = np.minimum(label[a], label[b])
        new = label.copy()
        np.minimum.at(new, a, low)
        np.minimum.at(new, b, low)
        new = new[new]
        if np.array_equal(new, label):
            break
        label = new
    return np.unique(label, return_inverse=True)[1]


def layout(mesh: Mesh) -> Layout:
    idx = mesh.indices
    nf = len(idx)
    pos_id = _ids(np.round(mesh.positions, 6))[idx]  # (F, 3)
    uv_id = _ids(np.column_stack([np.round(mesh.positions, 6), np.round(mesh.uvs, 6)]))[idx]
    rows = []
    for k, (i, j) in enumerate(_EDGES):
        pa, pb = pos_id[:, i], pos_id[:, j]
        ua, ub = uv_id[:, i], uv_id[:, j]
        swap = pa > pb
        rows.append(
            np.column_stack(
                [
                    np.where(swap, pb, pa),
                    np.where(swap, pa, pb),
                    np.where(swap, ub, ua),
                    np.where(swap, ua, ub),
                    np.arange(nf),
                    np.full(nf, k),
                    swap,
                ]
            )
        )
    e = np.concatenate(rows)
    e = e[np.lexsort((e[:, 3], e[:, 2], e[:, 1], e[:, 0]))]
    same_pos = (e[1:, 0] == e[:-1, 0]) & (e[1:, 1] == e[:-1, 1])
    same_uv = same_pos & (e[1:, 2] == e[:-1, 2]) & (e[1:, 3] == e[:-1, 3])
    first, second = e[:-1][same_uv], e[1:][same_uv]
    island = _components(nf, first[:, 4], second[:, 4])
    seam = same_pos & ~same_uv
    s1, s2 = e[:-1][seam], e[1:][seam]
    seams = np.column_stack([s1[:, 4], s1[:, 5], s2[:, 4], s2[:, 5]])
    return Layout(island, int(island.max()) + 1 if nf else 0, seams, s1[:, 6] != s2[:, 6])


def face_uv_areas(mesh: Mesh, faces: np.ndarray | None = None) -> np.ndarray:
    """(F,) each face's area in UV space (of `faces` only, in their order, when given), NaN and Inf
    counted as none."""
    uv = mesh.uvs[mesh.indices if faces is None else mesh.indices[faces]].astype(np.float64)
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    a = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    return np.where(np.isfinite(a), a, 0.0)


def island_cells(mesh: Mesh, faces: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """(H-1, W-1) bool: the map's 2x2 texel cells whose centres the faces' UV triangles cover
    (UVs taken modulo 1, as a repeating sampler reads them; a triangle spanning a whole tile
    covers every cell)."""
    h, w = shape
    cover = np.zeros((h - 1, w - 1), bool)
    uv = mesh.uvs[mesh.indices[faces]]  # (F, 3, 2)
    lo = np.floor(uv.min(axis=1))
    uv = uv - lo[:, None, :]
    big = (uv.max(axis=1) > 1.0).any(axis=1)
    if big.mean() > 0.5:
        cover[:] = True
        return cover
    # a cell centre is the shared texel corner: cell (j, i) sits at u = (i + 1) / w, v = 1 - (j + 1) / h
    cu = (np.arange(w - 1) + 1.0) / w
    cv = 1.0 - (np.arange(h - 1) + 1.0) / h
    tri = uv[~big]
    (x0, y0), (x1, y1), (x2, y2) = (tri[:, k].T for k in range(3))
    d = (y1 - y2) * (x0 - x2) + (x2 - x1) * (y0 - y2)
    # each triangle's cells: a box one cell wider than its UV bounds
    i_lo = np.maximum(np.floor(tri[:, :, 0].min(axis=1) * w).astype(np.int64) - 1, 0)
    i_hi = np.minimum(np.floor(tri[:, :, 0].max(axis=1) * w).astype(np.int64) + 1, w - 1)
    j_lo = np.maximum(np.floor((1 - tri[:, :, 1].max(axis=1)) * h).astype(np.int64) - 1, 0)
    j_hi = np.minimum(np.floor((1 - tri[:, :, 1].min(axis=1)) * h).astype(np.int64) + 1, h - 1)
    live = (np.abs(d) >= 1e-14) & (i_hi > i_lo) & (j_hi > j_lo)
    corners = (x0, y0, x1, y1, x2, y2, d)

    def fill(part: np.ndarray, kj: int, ki: int) -> None:
        """Cover the cells of triangles `part`, each tested over a kj x ki box from its (j_lo, i_lo)."""
        ii, jj = i_lo[part, None] + np.arange(ki), j_lo[part, None] + np.arange(kj)  # (C, ki), (C, kj)
        u = cu[np.minimum(ii, w - 2)][:, None, :]
        v = cv[np.minimum(jj, h - 2)][:, :, None]
        px0, py0, px1, py1, px2, py2, pd = (c[part, None, None] for c in corners)
        a = ((py1 - py2) * (u - px2) + (px2 - px1) * (v - py2)) / pd
        b = ((py2 - py0) * (u - px2) + (px0 - px2) * (v - py2)) / pd
        inside = (a >= 0) & (b >= 0) & (a + b <= 1)
        inside &= (ii < i_hi[part, None])[:, None, :] & (jj < j_hi[part, None])[:, :, None]
        c, r, q = np.nonzero(inside)
        cover[jj[c, r], ii[c, q]] = True

    box = np.maximum(i_hi - i_lo, j_hi - j_lo)
    done = ~live
    for k in _BOXES:  # triangles with boxes up to each size at once, in chunks of _CELLS cells
        group = np.flatnonzero(~done & (box <= k))
        done[group] = True
        for part in np.array_split(group, len(group) * k * k // _CELLS + 1):
            fill(part, k, k)
    for t in np.flatnonzero(~done):  # the few large ones, each over its own box
        fill(np.array([t]), int(j_hi[t] - j_lo[t]), int(i_hi[t] - i_lo[t]))
    return cover
