"""MikkTSpace's grouping of triangle corners, vectorised (scene/mikktspace.py uses it).

What the reference implementation (mikktspace.c, Morten Mikkelsen) groups, and so what this
reproduces, step by step:
- weld: corners with bit-identical position, normal and UV (as float32, the reference's input
  type; +0.0 == -0.0) are one vertex, whatever the index buffer says;
- degenerate: a triangle with two corners at the same position is left out of everything and
  copies its corners' frames afterwards (scene/mikktspace.py);
- neighbours: two triangles are neighbours across an edge whose welded ends they share in
  opposite directions (consistent winding); where more than two triangles share an edge, they
  pair in face order, the first unpaired one with the first later unpaired reversed one;
- groups: the corners at one welded vertex that are joined through neighbour edges at that
  vertex and have the same UV orientation. A triangle with no usable UV or 3D derivatives
  ("group with any") contributes nothing, joins the first group that reaches it (taking its
  orientation), and passes the group on to its other neighbours.
The only order dependence (which group a "group with any" triangle joins) is simulated in
face order, in Python, over the corners that touch such triangles.
"""

from __future__ import annotations

import numpy as np

from polarbump_gl.equal_rows import row_ids


def _f32_bits(a: np.ndarray) -> np.ndarray:
    """The float32 value's bits as int64, with -0.0 as +0.0 (equal as floats)."""
    return (np.asarray(a, np.float32) + np.float32(0.0)).view(np.int32).astype(np.int64)


def weld_ids(positions: np.ndarray, normals: np.ndarray, uvs: np.ndarray) -> np.ndarray:
    """(V,) welded vertex id: equal position, normal and UV."""
    return row_ids(np.concatenate([_f32_bits(positions), _f32_bits(normals), _f32_bits(uvs)], axis=1))


def neighbours(w: np.ndarray) -> np.ndarray:
    """(G*3,) the triangle across edge e (corners e -> e+1) of each triangle, -1 if none.
    w: (G, 3) welded ids of the good triangles."""
    a, b = w.reshape(-1), w[:, [1, 2, 0]].reshape(-1)
    n, m = (int(w.max()) + 1 if len(w) else 1), len(a)
    key = np.minimum(a, b) * n + np.maximum(a, b)
    bits = max(1, (m - 1).bit_length())
    if n * n < 2 ** (62 - bits):  # edge number packed below the key: np.sort, ties in edge order
        packed = np.sort((key << bits) | np.arange(m))
        order, ks = packed & ((1 << bits) - 1), packed >> bits
    else:
        order = np.argsort(key, kind="stable")  # ties in edge order, i.e. face order, as the reference
        ks = key[order]
    same = ks[1:] == ks[:-1]  # same[i]: sorted edges i and i + 1 share their ends
    before = np.r_[False, same[:-1]] if len(same) else same
    after = np.r_[same[1:], False] if len(same) else same
    nb = np.full(len(a), -1, np.int32 if m < 2**31 else np.int64)  # face ids: int32 halves the grouping's arrays
    first = np.flatnonzero(same & ~before & ~after)  # runs of exactly two edges
    e1, e2 = order[first], order[first + 1]
    opposite = a[e1] == b[e2]
    nb[e1[opposite]], nb[e2[opposite]] = e2[opposite] // 3, e1[opposite] // 3
    for s in np.flatnonzero(same & ~before & after):  # non-manifold edges: the reference's pairing, in order
        end = s + 1
        while end < len(same) and same[end]:
            end += 1
        edges = order[s : end + 1]
        for k, ea in enumerate(edges):
            if nb[ea] != -1:
                continue
            for eb in edges[k + 1 :]:
                if nb[eb] == -1 and a[eb] == b[ea]:
                    nb[ea], nb[eb] = eb // 3, ea // 3
                    break
    return nb


def fan_links(w: np.ndarray, nb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(G*3,) x 2: for each corner, the corner at the same welded vertex in the neighbour across
    its leading edge (e = i) and across its trailing edge (e = i - 1); -1 where none."""
    v = w.reshape(-1)
    lead = nb
    trail = nb.reshape(-1, 3)[:, [2, 0, 1]].reshape(-1)

    def corner_in(t: np.ndarray) -> np.ndarray:
        ok = t >= 0
        tt = np.where(ok, t, 0)
        wt = np.take(w, tt, axis=0)
        j = np.where(wt[:, 0] == v, 0, np.where(wt[:, 1] == v, 1, 2))  # the shared edge holds v
        return np.where(ok, 3 * tt + j.astype(tt.dtype), -1).astype(t.dtype)  # corner ids, in nb's type

    return corner_in(lead), corner_in(trail)


def _components(lead: np.ndarray, trail: np.ndarray, usable: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """(N,) lowest corner index of each corner's connected component over the usable links:
    min-label propagation with pointer jumping (fans are short paths or cycles)."""
    self_ = np.arange(len(lead), dtype=lead.dtype)
    nl, nr = np.where(usable[0], lead, self_), np.where(usable[1], trail, self_)
    lab = self_
    while True:
        new = np.minimum(lab, np.minimum(np.take(lab, nl), np.take(lab, nr)))
        new = np.take(new, new)
        if np.array_equal(new, lab):
            return lab
        lab = new


def corner_groups(w: np.ndarray, nb: np.ndarray, any_: np.ndarray, orient: np.ndarray) -> np.ndarray:
    """(G*3,) group id per corner: the lowest corner index of the group (its seed in the
    reference's face-order loop), -1 for a corner no group reached. any_, orient: (G,) bool."""
    lead, trail = fan_links(w, nb)
    if not any_.any() and (orient.all() or not orient.any()):  # the common case: every link counts
        return _components(lead, trail, (lead >= 0, trail >= 0))
    good = np.repeat(~any_, 3)
    corner_orient = np.repeat(orient, 3)

    def usable(link: np.ndarray) -> np.ndarray:
        t = np.where(link >= 0, link, 0)
        ok: np.ndarray = (link >= 0) & good & good[t] & (corner_orient[t] == corner_orient)
        return ok

    lab = _components(lead, trail, (usable(lead), usable(trail)))
    group = np.where(good, lab, -1)
    if any_.any():
        group = _join_group_with_any(group, lead, trail, any_, orient)
    return group


def _join_group_with_any(
    group: np.ndarray, lead: np.ndarray, trail: np.ndarray, any_: np.ndarray, orient: np.ndarray
) -> np.ndarray:
    """The reference's rule for "group with any" triangles, simulated in seed order over the
    pre-groups (components of good corners) that touch such a triangle."""
    corner_any = np.repeat(any_, 3)
    touch: dict[int, list[int]] = {}
    for link in (lead, trail):
        at = np.flatnonzero(~corner_any & (link >= 0))
        at = at[corner_any[link[at]]]
        for g, x in zip(group[at].tolist(), link[at].tolist()):
            touch.setdefault(g, []).append(x)
    out = group.copy()
    absorbed: dict[int, int] = {}
    adopted: dict[int, bool] = {}
    for seed in sorted(touch):
        if seed in absorbed:
            continue
        o = bool(orient[seed // 3])
        stack = list(touch[seed])
        while stack:
            x = stack.pop()
            if out[x] != -1:
                continue
            fx = x // 3
            if adopted.setdefault(fx, o) != o:
                continue
            out[x] = seed
            for y in (int(lead[x]), int(trail[x])):
                if y < 0:
                    continue
                if corner_any[y]:
                    stack.append(y)
                    continue
                p = int(group[y])
                if p > seed and p not in absorbed and bool(orient[p // 3]) == o:
                    absorbed[p] = seed
                    stack.extend(touch.get(p, ()))
    if absorbed:
        src = np.fromiter(absorbed.keys(), np.int64)
        dst = np.fromiter(absorbed.values(), np.int64)
        remap = np.arange(len(group))
        remap[src] = dst
        good = out >= 0
        out[good & ~corner_any] = remap[out[good & ~corner_any]]
    return out
