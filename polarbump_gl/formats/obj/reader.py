"""Wavefront OBJ read at NumPy speed, for the files that are plain triangle or quad meshes.

Every line is classified from its first bytes in one vectorised pass; the `v`, `vt`, `vn` and
`f` lines of each kind are joined and handed to NumPy's C number parser (np.fromstring) in one
call per kind, so the cost is a few passes over the bytes whatever the size, where trimesh's
reader splits and joins Python strings per face (docs/scaling.md has the figures).

The result is what trimesh gives for the same file (tests/test_fast_paths.py checks it): a
vertex per distinct (v, vt, vn) triple in order of v, quads split as trimesh splits them
(all first halves, then all second halves), faces grouped by `usemtl` material. Where the
file has no `vn`, the normals follow its smoothing groups (`s`; smoothing_groups.py), face by face,
which trimesh does not read: vertices are split by normal there.

A file with anything else (polygons of more than four corners, mixed face layouts, negative
or zero indices, an index past the end, free-form geometry, lines with leading blanks, line
continuations, NaN spelled out) returns None and goes to trimesh, so odd files keep exactly
the behaviour they had.
"""

from __future__ import annotations

import mmap
import os
import warnings
from dataclasses import dataclass, field

import numpy as np

from polarbump_gl.formats.obj.parallel_numbers import parse_blocks
from polarbump_gl.formats.obj.smoothing_groups import flat_face_count, group_normals, smoothing_group
from polarbump_gl.formats.obj.text import content_span

# Statements that carry no geometry, and those whose lines are read one by one here.
_SKIPPED = {b"o", b"g", b"s", b"mtllib", b"usemtl"}
_NUMBERS = bytes.maketrans(b"vtnf/\t", b"      ")  # keywords and slashes become separators
_CHUNK = 1 << 22  # bytes per pass when finding line ends: bounds the temporary masks
_LINES = 1 << 16  # lines per parse step: the text copies and parser temporaries stay small


@dataclass
class ObjPart:
    material: str | None  # the `usemtl` name its faces follow (None before any usemtl)
    positions: np.ndarray  # (V, 3) float64
    uvs: np.ndarray  # (V, 2) float64
    normals: np.ndarray  # (V, 3) float64: the file's vn, else by smoothing group (smoothing_groups.py)
    indices: np.ndarray  # (F, 3) int64
    file_normals: bool  # True when the normals came from vn lines
    flat_faces: int = 0  # triangles shaded flat: no vn and in no smoothing group


@dataclass
class ObjFile:
    parts: list[ObjPart]
    mtllibs: list[str] = field(default_factory=list)  # in file order
    used: list[str] = field(default_factory=list)  # usemtl names in order of first appearance


def read_obj(path, smooth_all: bool = False) -> ObjFile | None:
    """The OBJ at `path`, or None when it is not a file the fast reader handles. The file is
    memory-mapped: its bytes stay in the page cache, not on the heap. smooth_all: without vn,
    every face in one smoothing group (smoothing_groups.py)."""
    with open(path, "rb") as f:
        if os.fstat(f.fileno()).st_size == 0:
            return None
        mm = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
    try:
        return parse_obj(mm, smooth_all)
    finally:
        try:
            mm.close()
        except BufferError:  # an array still views it (an exception's frames): the GC closes it
            pass


def _line_ends(data: bytes) -> np.ndarray:
    arr = np.frombuffer(data, np.uint8)
    parts = [np.flatnonzero(arr[s : s + _CHUNK] == 10) + s for s in range(0, len(arr), _CHUNK)]
    return np.concatenate(parts) if parts else np.zeros(0, np.int64)


def _runs_text(data: bytes, starts: np.ndarray, ends: np.ndarray, lines: np.ndarray) -> bytes:
    """The bytes of `lines` (indices into starts/ends), joined; one slice per run of adjacent lines."""
    if len(lines) == 0:
        return b""
    brk = np.flatnonzero(np.diff(lines) != 1)
    first = np.r_[lines[0], lines[brk + 1]]
    last = np.r_[lines[brk], lines[-1]]
    if len(first) == 1:
        return data[starts[first[0]] : ends[last[0]] + 1]
    return b"".join(data[starts[a] : ends[b] + 1] for a, b in zip(first.tolist(), last.tolist()))


def _numbers(text: bytes, dtype) -> np.ndarray:
    """Every number in `text`; an empty array if something else stands there (NumPy stops at
    it, with a warning or a ValueError by version): the callers' counts then reject the text."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return np.fromstring(text.translate(_NUMBERS), dtype=dtype, sep=" ")
        except ValueError:
            return np.zeros(0, dtype)


def _floats(data, starts, ends, lines, widths: tuple[int, ...]) -> np.ndarray | None:
    """(len(lines), w) rows, w one of `widths` and the same on every line, parsed _LINES lines
    at a time; None if the lines are ragged or hold something that is not a number (NumPy's
    parser stops there, which shows as a short count)."""
    out = None
    blocks = range(0, len(lines), _LINES)
    texts = [_runs_text(data, starts, ends, lines[a : a + _LINES]) for a in blocks]
    for a, vals in zip(blocks, parse_blocks(_numbers, texts, np.float64)):
        part = lines[a : a + _LINES]
        w = next((w for w in widths if vals.size == len(part) * w), None)
        if w is None or (out is not None and w != out.shape[1]):
            return None
        if out is None:
            out = np.empty((len(lines), w))
        out[a : a + len(part)] = vals.reshape(len(part), w)
    return out


def _face_layout(line: bytes) -> tuple[int, int, tuple[bool, bool]] | None:
    """(corners, numbers per corner, (has vt, has vn)) of one `f` line, or None if unusable."""
    refs = line.split()[1:]
    shapes = {tuple(bool(x) for x in r.split(b"/")) for r in refs}
    if len(shapes) != 1:
        return None
    shape = shapes.pop()
    layouts = {(True,): (False, False), (True, True): (True, False), (True, False, True): (False, True)}
    layouts[(True, True, True)] = (True, True)
    if shape not in layouts or not 3 <= len(refs) <= 4:
        return None
    return len(refs), sum(shape), layouts[shape]


def _faces(data, starts, ends, lines, first: bytes):
    """(corners, v, vt, vn) index arrays (F, corners), zero-based, or None (see the module doc)."""
    layout = _face_layout(first)
    if layout is None:
        return None
    corners, per, (has_t, has_n) = layout
    width = corners * per
    vals = np.empty((len(lines), width), np.int32 if len(lines) * width < 2**31 else np.int64)
    blocks, texts = range(0, len(lines), _LINES), []
    for a in blocks:
        text = _runs_text(data, starts, ends, lines[a : a + _LINES])
        # Every line must have the same layout. A 0 after each line marks its end (OBJ indices
        # are never 0), so each line's count of numbers is checked; the slash counts pin the layout.
        n = len(lines[a : a + _LINES])
        if text.count(b"/") != n * first.count(b"/") or text.count(b"//") != n * first.count(b"//"):
            return None
        texts.append(text.replace(b"\n", b" 0\n"))
    for a, got in zip(blocks, parse_blocks(_numbers, texts, np.int64)):
        n = len(lines[a : a + _LINES])
        if got.size != n * (width + 1):
            return None
        got = got.reshape(n, width + 1)
        if got[:, width].any() or got[:, :width].min(initial=1) < 1:  # ragged; relative or 0 indices
            return None
        if got[:, :width].max(initial=0) >= np.iinfo(vals.dtype).max:
            return None
        vals[a : a + n] = got[:, :width]
    vals -= 1
    cols = vals.reshape(len(lines), corners, per)
    fv = cols[:, :, 0]
    ft = cols[:, :, 1] if has_t else None
    fn = cols[:, :, per - 1] if has_n else None
    return corners, fv, ft, fn


def _triangles(a: np.ndarray, corners: int) -> np.ndarray:
    """Quads split as trimesh.geometry.triangulate_quads splits them."""
    return a if corners == 3 else np.vstack([a[:, [0, 1, 2]], a[:, [2, 3, 0]]])


def _unmerge(fv, ft, fn, sizes):
    """One vertex per distinct (v, vt, vn) corner triple, ordered by v as trimesh orders them.
    Returns (faces, v index, vt index, vn index or None) per new vertex."""
    nv, nt, nn = sizes
    same = (ft is None or np.array_equal(fv, ft)) and (fn is None or np.array_equal(fv, fn))
    if same:  # "k/k/k": the vertex is v itself; mark, then renumber (linear, no sort)
        used = np.zeros(nv, bool)
        used[fv.reshape(-1)] = True
        remap = np.cumsum(used) - 1
        keep = np.flatnonzero(used)
        return remap[fv], keep, keep if ft is not None else None, keep if fn is not None else None
    key = fv.reshape(-1).astype(np.int64)
    if ft is not None:
        key = key * nt + ft.reshape(-1)  # < nv * nt: fits int64 for any file that fits in memory
    uniq, inv = np.unique(key, return_inverse=True)
    v_of, t_of = (uniq // nt, uniq % nt) if ft is not None else (uniq, None)
    n_of = None
    if fn is not None:
        uniq2, inv = np.unique(inv * nn + fn.reshape(-1), return_inverse=True)
        first = uniq2 // nn
        v_of, n_of = v_of[first], uniq2 % nn
        t_of = None if t_of is None else t_of[first]
    return inv.reshape(fv.shape), v_of, t_of, n_of


def _take(a: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """a[rows], without the copy when rows is every row in order (the common "k/k/k" file)."""
    return a if len(rows) == len(a) and (len(a) == 0 or rows[-1] == len(a) - 1) and _is_range(rows) else a[rows]


def _is_range(rows: np.ndarray) -> bool:
    return bool(rows[0] == 0 and np.all(np.diff(rows) == 1))


def _clean_text(data):
    """The file's bytes as this reader parses them (the padding off, LF line ends, a final LF),
    or None for a form it leaves to trimesh (line continuations, a lone CR)."""
    start, end = content_span(data)  # a BOM, trailing NULs (ZBrush) and blanks: not content
    if (start, end) != (0, len(data)):
        data = bytes(data[start:end]) + b"\n"
    if data.find(b"\\\n") >= 0 or data.find(b"\\\r\n") >= 0:
        return None  # line continuations
    if data.find(b"\r") >= 0:
        data = bytes(data).replace(b"\r\n", b"\n")
        if b"\r" in data:
            return None
    if data[-1:] != b"\n":
        data = bytes(data) + b"\n"
    return data


def _directives(data, starts: np.ndarray, ends: np.ndarray, other: np.ndarray) -> tuple[list, ...] | None:
    """mtllib, usemtl and s lines: (mtllibs, used materials, usemtl line numbers and names, s
    line numbers and groups); None where a line is one this reader leaves to trimesh."""
    mtllibs, used, mat_lines, mat_names, s_lines, s_groups = [], [], [], [], [], []
    for i in np.flatnonzero(other).tolist():
        line = data[starts[i] : ends[i]]
        words = line.split(None, 1)
        if not words:
            continue  # blanks only
        if words[0] not in _SKIPPED or line[:1].isspace():
            return None
        rest = words[1].strip().decode("utf-8", "replace") if len(words) > 1 else ""
        if words[0] == b"mtllib" and rest:
            mtllibs.append(rest)
        elif words[0] == b"s":
            s_lines.append(i)
            s_groups.append(smoothing_group(rest))
        elif words[0] == b"usemtl" and rest:
            mat_lines.append(i)
            mat_names.append(rest)
            if rest not in used:
                used.append(rest)
    return mtllibs, used, mat_lines, mat_names, s_lines, s_groups


def parse_obj(data, smooth_all: bool = False) -> ObjFile | None:
    """data: bytes, or a read-only mmap of the file."""
    data = _clean_text(data)
    if data is None:
        return None
    ends = _line_ends(data)
    if len(data) < 2**31:
        ends = ends.astype(np.int32)  # half the memory of the per-line arrays
    starts = np.r_[np.zeros(1, ends.dtype), ends[:-1] + 1]
    arr = np.frombuffer(data, np.uint8)
    c0, c1, c2 = (arr[np.minimum(starts + k, len(arr) - 1)] for k in range(3))
    del arr  # no view of an mmap may outlive the call
    blank = (c1 == 32) | (c1 == 9)
    kinds = {
        b"v": (c0 == ord("v")) & blank,
        b"vt": (c0 == ord("v")) & (c1 == ord("t")) & ((c2 == 32) | (c2 == 9)),
        b"vn": (c0 == ord("v")) & (c1 == ord("n")) & ((c2 == 32) | (c2 == 9)),
        b"f": (c0 == ord("f")) & blank,
    }
    other = ~(kinds[b"v"] | kinds[b"vt"] | kinds[b"vn"] | kinds[b"f"] | (c0 == 10) | (c0 == ord("#")))
    found = _directives(data, starts, ends, other)
    if found is None:
        return None
    mtllibs, used, mat_lines, mat_names, s_lines, s_groups = found
    lines = {k: np.flatnonzero(m).astype(ends.dtype) for k, m in kinds.items()}
    del c0, c1, c2, kinds, other
    if len(lines[b"f"]) == 0 or len(lines[b"v"]) == 0 or len(lines[b"vt"]) == 0:
        return None  # no faces, or no UVs: trimesh's path words those cases
    v = _floats(data, starts, ends, lines[b"v"], (3,))
    vt = _floats(data, starts, ends, lines[b"vt"], (2, 3))
    vn = None
    if len(lines[b"vn"]):
        vn = _floats(data, starts, ends, lines[b"vn"], (3,))
        if vn is None:
            return None
    fl = lines[b"f"]
    faces = _faces(data, starts, ends, fl, bytes(data[starts[fl[0]] : ends[fl[0]]]))
    if v is None or vt is None or faces is None:
        return None
    corners, fv, ft, fn = faces
    if (
        ft is None
        or fv.max() >= len(v)
        or ft.max() >= len(vt)
        or (fn is not None and (vn is None or fn.max() >= len(vn)))
    ):
        return None  # out-of-range indices: trimesh's path words the error
    # the material and the smoothing group of each face: the last usemtl and s lines above it
    mat_of = np.searchsorted(np.asarray(mat_lines, np.int64), fl, side="right") - 1
    s_of = np.searchsorted(np.asarray(s_lines, np.int64), fl, side="right") - 1
    group_of = np.where(s_of >= 0, np.asarray([0] + s_groups, np.int64)[s_of + 1], 0) if not smooth_all else None
    parts = _parts((v, vt, vn), (corners, fv, ft, fn), mat_of, [None] + mat_names, group_of)
    return ObjFile(parts, mtllibs, used)


def _parts(arrays: tuple, faces: tuple, mat_of: np.ndarray, names: list, group_of: np.ndarray | None) -> list[ObjPart]:
    """One ObjPart per material: its faces' corners unmerged into vertices, with the file's
    normals or, without vn, normals by smoothing group (group_of None: all smooth)."""
    v, vt, vn = arrays
    corners, fv, ft, fn = faces
    groups: dict[str | None, list[int]] = {}
    for m in np.unique(mat_of).tolist():
        groups.setdefault(names[m + 1], []).append(m)
    parts = []
    for name, ms in groups.items():
        sel = np.isin(mat_of, ms) if len(groups) > 1 else slice(None)
        tv, tt, tn = (None if a is None else _triangles(a[sel], corners) for a in (fv, ft, fn))
        new_faces, iv, it, inn = _unmerge(tv, tt, tn, (len(v), len(vt), 0 if vn is None else len(vn)))
        pos, uv = _take(v, iv), _take(vt, it)[:, :2]
        flat = 0
        if vn is not None and inn is not None:
            nrm = _take(vn, inn)
        else:  # by smoothing group; all in one with smooth_all
            g = np.ones(len(new_faces), np.int64) if group_of is None else group_of[sel]
            g = g if corners == 3 or group_of is None else np.r_[g, g]  # quads split as _triangles does
            pos, uv, nrm, new_faces = group_normals(pos, uv, new_faces, g)
            flat = flat_face_count(g)
        parts.append(ObjPart(name, pos, uv, nrm, new_faces.astype(np.int64, copy=False), inn is not None, flat))
    return parts
