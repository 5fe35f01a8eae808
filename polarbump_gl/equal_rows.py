"""Equal rows of an integer array found in O(n log n) with a one-dimensional sort.

np.unique(keys, axis=0) sorts rows as opaque byte strings, many times slower than sorting
int64 (and it dominated tangent welding and the polar axis search on big meshes). Here each
row is hashed to one int64, the hashes are sorted, and rows with equal hashes are checked to
be equal; only if two different rows share a hash (a collision, never seen in practice) does
it fall back to np.unique on the rows, so the result is always exact.
"""

from __future__ import annotations

import numpy as np

# odd 64-bit multipliers (from splitmix64): products wrap modulo 2**64, which mixes the columns
_MULT = np.array([0x9E3779B97F4A7C15, 0xBF58476D1CE4E5B9, 0x94D049BB133111EB], dtype=np.uint64)


def _hash(keys: np.ndarray) -> np.ndarray:
    k = np.ascontiguousarray(keys).view(np.uint64).reshape(len(keys), -1)
    h = np.zeros(len(k), np.uint64)
    with np.errstate(over="ignore"):
        for c in range(k.shape[1]):
            h = (h ^ k[:, c]) * _MULT[c % 3]
            h ^= h >> np.uint64(29)
    return h


def row_groups(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(group, first): group[i] numbers row i's class of equal rows (0 .. G-1, in order of the
    sorted hashes), first[g] is the lowest row index of class g. keys: (n, k) int64."""
    keys = np.asarray(keys, dtype=np.int64).reshape(len(keys), -1)
    n = len(keys)
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    h = _hash(keys)
    order = np.argsort(h, kind="stable")
    h = h[order]
    new = np.r_[True, h[1:] != h[:-1]]
    dup = np.flatnonzero(~new)  # sorted positions whose row should equal the one before
    if not np.array_equal(keys[order[dup]], keys[order[dup - 1]]):  # a collision: exact slow path
        _, first, group = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        return group.reshape(-1), first
    sorted_group = np.cumsum(new) - 1
    group = np.empty(n, np.int64)
    group[order] = sorted_group
    first = order[new]  # stable sort: the first of each run is the lowest index
    return group, first


def row_ids(keys: np.ndarray) -> np.ndarray:
    """(n,) an id per row, equal exactly for equal rows (0 .. G-1, not in row order). The row
    number is packed below the hash's top bits, so one np.sort (several times faster than an
    argsort) orders the rows; rows sharing those bits are checked to be equal, and a collision
    falls back to row_groups."""
    keys = np.asarray(keys, dtype=np.int64).reshape(len(keys), -1)
    n = len(keys)
    if n == 0:
        return np.zeros(0, np.int64)
    bits = np.uint64(max(1, (n - 1).bit_length()))
    packed = np.sort((_hash(keys) >> bits << bits) | np.arange(n, dtype=np.uint64))
    order = (packed & ((np.uint64(1) << bits) - np.uint64(1))).astype(np.int64)
    top = packed >> bits
    new = np.r_[True, top[1:] != top[:-1]]
    dup = np.flatnonzero(~new)
    if not np.array_equal(keys[order[dup]], keys[order[dup - 1]]):  # a collision: exact slow path
        return row_groups(keys)[0]
    ids = np.empty(n, np.int64)
    ids[order] = np.cumsum(new) - 1
    return ids
