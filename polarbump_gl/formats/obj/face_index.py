"""The first face index of an OBJ file that points past its vertices, in the file's own terms.

Readers index their arrays with the file's face indices, so an index past the end surfaces as
NumPy's "index 8 is out of bounds for axis 0 with size 3": 0-based, and no line. This finds the
line and the index as the file writes it (1-based, or negative counting back from the end), so
the error reads "line 7: face index 9 (v) ... the file has 3". Only called once a reader has
failed, so a plain line loop is fast enough.
"""

from __future__ import annotations

_KINDS = ("v", "vt", "vn")  # the slots of a face corner v/vt/vn


def _counts(lines: list[str]) -> dict[str, int]:
    counts = dict.fromkeys(_KINDS, 0)
    for line in lines:
        word = line.split(None, 1)[:1]
        if word and word[0] in counts:
            counts[word[0]] += 1
    return counts


def _corner_problem(corner: str, counts: dict[str, int]) -> str | None:
    for slot, text in zip(_KINDS, corner.split("/")):
        if not text:
            continue
        try:
            i = int(text)
        except ValueError:
            return f"face index {text!r} ({slot}) is not a whole number"
        n = counts[slot]
        if i == 0 or i > n or i < -n:
            return f"face index {i} ({slot}) is out of range: the file has {n} {slot} line{'s' * (n != 1)}"
    return None


def bad_face_index(text: str) -> str | None:
    """'line N: face index I (v) is out of range: ...' for the first bad corner, else None."""
    lines = text.splitlines()
    counts = _counts(lines)
    for number, line in enumerate(lines, 1):
        words = line.split()
        if not words or words[0] != "f":
            continue
        for corner in words[1:]:
            problem = _corner_problem(corner, counts)
            if problem:
                return f"line {number}: {problem}"
    return None
