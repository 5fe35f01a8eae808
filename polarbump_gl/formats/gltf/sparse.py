"""Sparse accessors (glTF 2.0 section 3.6.2.3): a base (its bufferView, or zeros without
one) with `sparse.count` elements replaced, at strictly increasing indices, by values that
are tightly packed in their own bufferViews. Every index and byte range is checked against
the accessor and its views before a byte is read."""

from __future__ import annotations

import numpy as np

_INDEX_TYPES = {5121: "<u1", 5123: "<u2", 5125: "<u4"}


def apply_sparse(reader, index: int, acc: dict, arr: np.ndarray) -> np.ndarray:
    """`arr` (count, ncomp), the accessor's base in its own component type, with the sparse
    substitutions made in place."""
    what = f"accessor {index} sparse"
    sparse = reader.dict_(acc["sparse"], what)
    count, ncomp = arr.shape
    n = reader.int_(sparse.get("count"), f"{what} count", 1, count)
    ind = reader.dict_(sparse.get("indices"), f"{what} indices")
    ctype = ind.get("componentType")
    if ctype not in _INDEX_TYPES:
        reader.fail(f"{what} indices componentType must be 5121, 5123 or 5125, got {str(ctype)[:20]}")
    idx = _packed(reader, ind, np.dtype(_INDEX_TYPES[ctype]), 1, n, f"{what} indices")[:, 0].astype(np.int64)
    if idx.max() >= count:
        reader.fail(f"{what} index {int(idx.max())} out of range of the accessor's {count} elements")
    if n > 1 and not (np.diff(idx) > 0).all():
        k = int(np.flatnonzero(np.diff(idx) <= 0)[0]) + 1
        reader.fail(f"{what} indices must strictly increase: index {k} is {int(idx[k])} after {int(idx[k - 1])}")
    values = reader.dict_(sparse.get("values"), f"{what} values")
    arr[idx] = _packed(reader, values, arr.dtype, ncomp, n, f"{what} values")
    return arr


def _packed(reader, ref: dict, dtype: np.dtype, ncomp: int, n: int, what: str) -> np.ndarray:
    """n tightly packed elements of ncomp components at ref's bufferView + byteOffset."""
    view = reader.int_(ref.get("bufferView"), f"{what} bufferView")
    data, vstart, vend, stride = reader.buffer_view(view)
    if stride is not None:
        reader.fail(f"{what}: bufferView {view} has a byteStride; sparse data must be tightly packed")
    start = vstart + reader.int_(ref.get("byteOffset", 0), f"{what} byteOffset")
    end = start + n * ncomp * dtype.itemsize
    if end > vend:
        reader.fail(f"{what} reads bytes {start}..{end} past the end of bufferView {view} (bytes {vstart}..{vend})")
    return np.frombuffer(data, dtype, n * ncomp, offset=start).reshape(n, ncomp)
