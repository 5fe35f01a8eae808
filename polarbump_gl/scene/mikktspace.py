"""Per-corner tangents as MikkTSpace computes them (Mikkelsen 2008, and the comments of the
reference mikktspace.c), vectorised with NumPy; written from the algorithm, not from its code.

T points along +u, B = w * cross(N, T) points along +v, w = -1 on mirrored UV islands.
1. The corners are grouped (scene/mikk_groups.py): welded by equal position, normal and UV,
   joined only through shared edges, split by UV orientation.
2. Each good triangle's unit dP/du is projected onto the tangent plane of the corner's normal
   and normalised, weighted by the corner angle between its two edges, themselves projected
   onto that plane, and summed over the group; the sum normalised is the group's tangent.
   w is the group's orientation (+1 where the UV triangle is counter-clockwise).
3. A triangle with two corners at one position copies, per corner, the frame of the first good
   corner welded to it.
Where the reference has no frame (a corner no group reached, a group whose sum is zero) it
returns (1, 0, 0) or (0, 0, 0): `defined` is False there, and T is the axis least aligned
with N made orthogonal to it (what chunks/tbn_frame.glsl falls back to), w the reference's (-1 for
an ungrouped corner).
Not reproduced: the 180-degree angular threshold splits a group only where two of its
projected tangents are exactly opposite in float32; quads (a Mesh holds triangles).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from polarbump_gl.scene.mikk_groups import corner_groups, neighbours, weld_ids
from polarbump_gl.vectors import any_perpendicular, unit_rows

FLT_MIN = float(np.finfo(np.float32).tiny)  # the reference's "not zero" threshold
FACES_PER_CHUNK = 1 << 16  # faces per chunk of the elementwise steps: bounded temporaries


@dataclass
class CornerTangents:
    """Per corner (F, 3): tangent xyz (F, 3, 3), w, defined (the reference has a frame there),
    and frame id (corners with equal ids have the same tangent; -1: the vertex's fallback)."""

    tangent: np.ndarray
    w: np.ndarray
    defined: np.ndarray
    frame: np.ndarray


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot of (3, G) component arrays (contiguous rows: fast elementwise NumPy)."""
    out: np.ndarray = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    return out


def face_derivatives(e: list[np.ndarray], t: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit dP/du per triangle as (3, G), its UV orientation and the "group with any" flag (no
    usable UV area, or a zero dP/du or dP/dv). e: the edges p1 - p0, p2 - p1, p0 - p2 as
    (3, G); t: the three corners' UVs as (2, G)."""
    t21, t31 = t[1] - t[0], t[2] - t[0]
    area = t21[0] * t31[1] - t21[1] * t31[0]
    os_ = t31[1] * e[0] + t21[1] * e[2]  # area * dP/du (p2 - p0 = -e[2])
    ot = t21[0] * e[2] + t31[0] * e[0]
    ot *= -1.0  # area * dP/dv
    len_s, len_t = np.sqrt(_dot(os_, os_)), np.sqrt(_dot(ot, ot))
    orient = area > 0.0
    abs_area = np.abs(area)
    ok = abs_area > FLT_MIN
    safe = np.where(ok, abs_area, 1.0)
    good = ok & (len_s > FLT_MIN * safe) & (len_t > FLT_MIN * safe)
    scale = np.where(len_s > FLT_MIN, np.where(orient, 1.0, -1.0) / np.where(len_s > 0, len_s, 1.0), 1.0)
    return os_ * scale, orient, ~good


def _corner_contribution(
    e: list[np.ndarray], ee: list[np.ndarray], nk: np.ndarray, vos: np.ndarray, k: int
) -> np.ndarray:
    """(3, G) corner k's share: dP/du projected onto the tangent plane of its normal nk and
    normalised, times the angle between its two edges projected onto that plane (a zero
    projected edge gives cos 0, 90 degrees, as the reference). Corner k's edges are
    -e[k - 1] and e[k]; ee holds the edges' squared lengths."""
    na, nb = -_dot(nk, e[k - 1]), _dot(nk, e[k])
    aa = np.maximum(ee[k - 1] - na * na, 0.0)
    bb = np.maximum(ee[k] - nb * nb, 0.0)
    den = np.sqrt(aa * bb)
    cos = np.where(den > 0.0, (-_dot(e[k - 1], e[k]) - na * nb) / np.where(den > 0.0, den, 1.0), 0.0)
    angle = np.arccos(np.clip(cos, -1.0, 1.0))
    tk = vos - _dot(nk, vos) * nk
    length = np.sqrt(_dot(tk, tk))
    out: np.ndarray = tk * np.where(length > 0.0, angle / np.where(length > 0.0, length, 1.0), 0.0)
    return out


def _edges(pt: np.ndarray, cols: list[np.ndarray]) -> list[np.ndarray]:
    """p1 - p0, p2 - p1, p0 - p2 as (3, G), with at most two corners' positions held at once."""
    p0, p1 = (np.take(pt, c, axis=1) for c in cols[:2])
    e0 = p1 - p0
    p2 = np.take(pt, cols[2], axis=1)
    p1 = np.subtract(p2, p1, out=p1)
    return [e0, p1, np.subtract(p0, p2, out=p0)]


def _gather_rows(unit: np.ndarray, ids: np.ndarray) -> np.ndarray:
    """(len(ids), 3): unit's columns at ids, one component at a time (no (3, N) temporary)."""
    out = np.empty((len(ids), 3))
    for c in range(3):
        out[:, c] = np.take(unit[c], ids)
    return out


def _chunks(n: int) -> Iterator[slice]:
    """Slices of FACES_PER_CHUNK faces: elementwise steps run on each, so their temporaries are
    bounded and every element is computed as it would be on the whole array."""
    return (slice(s, min(s + FACES_PER_CHUNK, n)) for s in range(0, n, FACES_PER_CHUNK))


def _derivatives_by_chunk(
    e: list[np.ndarray], ut: np.ndarray, cols: list[np.ndarray]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """face_derivatives over chunks of faces, the UVs gathered per chunk."""
    n = len(cols[0])
    vos, orient, any_ = np.empty((3, n)), np.empty(n, bool), np.empty(n, bool)
    for sl in _chunks(n):
        t = [np.take(ut, c[sl], axis=1) for c in cols]
        vos[:, sl], orient[sl], any_[sl] = face_derivatives([q[:, sl] for q in e], t)
    return vos, orient, any_


def _contributions_by_chunk(
    e: list[np.ndarray], ee: list[np.ndarray], nt: np.ndarray, cols: list[np.ndarray], vos: np.ndarray
) -> list[np.ndarray]:
    """The three corners' _corner_contribution over chunks of faces, the normals gathered per chunk."""
    n = len(cols[0])
    out = [np.empty((3, n)) for _ in range(3)]
    for sl in _chunks(n):
        es, ees = [q[:, sl] for q in e], [q[sl] for q in ee]
        for k in range(3):
            out[k][:, sl] = _corner_contribution(es, ees, np.take(nt, cols[k][sl], axis=1), vos[:, sl], k)
    return out


def _accumulate(group: np.ndarray, any_: np.ndarray, contrib: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(3, N) the summed contributions per group id and (N,) whether the sum is non-zero."""
    n_corner = len(group)
    gs = np.concatenate([group[k::3] for k in range(3)])  # contributions come corner by corner
    use = gs >= 0
    if any_.any():
        use &= ~np.tile(any_, 3)
    full = bool(use.all())
    acc = np.empty((3, n_corner))
    for c in range(3):
        wts = np.concatenate([q[c] for q in contrib])
        acc[c] = np.bincount(gs if full else gs[use], weights=wts if full else wts[use], minlength=n_corner)
    length = np.sqrt(_dot(acc, acc))
    acc /= np.where(length > 0.0, length, 1.0)  # in place: no second (3, 3F) array at the peak
    return acc, length > 0.0


def corner_tangents(positions: np.ndarray, normals: np.ndarray, uvs: np.ndarray, indices: np.ndarray) -> CornerTangents:
    """MikkTSpace tangents for every corner of `indices` (F, 3); normals are used unit length."""
    positions = np.asarray(positions, np.float64)
    nrm = unit_rows(np.asarray(normals, np.float64), 0.0)[0]
    uvs = np.asarray(uvs, np.float64)
    indices = np.asarray(indices, np.int64).reshape(-1, 3)
    nf = len(indices)
    wid = weld_ids(positions, nrm, uvs)
    pt, nt, ut = (np.ascontiguousarray(a.T) for a in (positions, nrm, uvs))
    cols = [np.ascontiguousarray(indices[:, k]) for k in range(3)]
    e = _edges(pt, cols)  # np.take: several times faster than pt[:, c]
    good_face = _same_position_free(e, pt, cols)
    all_good = bool(good_face.all())
    gf = np.arange(nf) if all_good else np.flatnonzero(good_face)
    if not all_good:
        cols, e = [c[gf] for c in cols], [q[:, gf] for q in e]
    vos, orient, any_ = _derivatives_by_chunk(e, ut, cols)
    del e, ut  # not held through the grouping, whose temporaries peak: e is gathered again below
    w = np.column_stack([np.take(wid, c) for c in cols])
    group = corner_groups(w, neighbours(w), any_, orient)
    if all_good:
        del w  # only the degenerate faces' copy reads it
    e = _edges(pt, cols)  # the same differences of the same values as above: bit-equal
    ee = [_dot(q, q) for q in e]
    contrib = _contributions_by_chunk(e, ee, nt, cols, vos)
    del e, ee
    unit, nonzero = _accumulate(group, any_, contrib)
    del contrib

    grouped = group >= 0
    gsafe = np.where(grouped, group, 0)
    defined_g = grouped & nonzero[gsafe]
    w_g = np.where(grouped, np.where(orient[gsafe // 3], 1.0, -1.0), -1.0)
    frame_g = np.where(grouped, group, -1)
    if all_good:
        tangent = _gather_rows(unit, gsafe)
        del unit
        w_out, defined, frame = w_g, defined_g, frame_g
    else:
        tangent = np.empty((3 * nf, 3))
        w_out, defined, frame = np.full(3 * nf, -1.0), np.zeros(3 * nf, bool), np.full(3 * nf, -1, np.int64)
        gc = (3 * gf[:, None] + np.arange(3)).reshape(-1)
        tangent[gc] = _gather_rows(unit, gsafe)
        w_out[gc], defined[gc], frame[gc] = w_g, defined_g, frame_g
        bad = np.flatnonzero(~good_face)
        _copy_to_degenerate(bad, indices, wid, gc, w.reshape(-1), (tangent, w_out, defined, frame))
    undefined = np.flatnonzero(~defined)
    if len(undefined):  # the reference's (1, 0, 0) or (0, 0, 0): the shader's fallback axis instead
        tangent[undefined] = any_perpendicular(nrm[indices.reshape(-1)[undefined]])
    return CornerTangents(tangent.reshape(nf, 3, 3), w_out.reshape(nf, 3), defined.reshape(nf, 3), frame.reshape(nf, 3))


def _same_position_free(e: list[np.ndarray], pt: np.ndarray, cols: list[np.ndarray]) -> np.ndarray:
    """(F,) no two corners at one position, compared as float32 (what the reference sees). Only
    faces with an edge e (p1 - p0, p2 - p1, p0 - p2) within float32 rounding are compared."""
    out = np.ones(len(cols[0]), bool)
    tiny = max(float(np.abs(pt).max()), 1e-300) * 2.0**-22 if pt.size else 0.0
    for k, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        near = np.flatnonzero((np.abs(e[k][0]) <= tiny) & (np.abs(e[k][1]) <= tiny) & (np.abs(e[k][2]) <= tiny))
        if len(near):
            a = pt[:, cols[i][near]].astype(np.float32)
            b = pt[:, cols[j][near]].astype(np.float32)
            out[near[np.all(a == b, axis=0)]] = False
    return out


def _copy_to_degenerate(
    bad: np.ndarray,
    indices: np.ndarray,
    wid: np.ndarray,
    good_corners: np.ndarray,
    good_wid: np.ndarray,
    arrays: tuple[np.ndarray, ...],
) -> None:
    """Each corner of a degenerate triangle takes the frame of the first good corner (in face
    order) with its welded vertex; none: the reference's default, left as it is."""
    dst = (3 * bad[:, None] + np.arange(3)).reshape(-1)
    want = wid[indices[bad].reshape(-1)]
    hit = np.isin(good_wid, want)
    cand_w, cand_c = good_wid[hit], good_corners[hit]  # good corners ascend: the first is the lowest
    if len(cand_w) == 0:
        return
    order = np.argsort(cand_w, kind="stable")
    cand_w, cand_c = cand_w[order], cand_c[order]
    at = np.searchsorted(cand_w, want)
    found = cand_w[np.minimum(at, len(cand_w) - 1)] == want
    src = cand_c[np.minimum(at, len(cand_c) - 1)]
    for arr in arrays:
        arr[dst[found]] = arr[src[found]]
