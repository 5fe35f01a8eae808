"""What makes OBJ bytes text: the padding real exporters leave around it is not content.

A UTF-8 byte-order mark at the start, NUL bytes and blanks at the end (ZBrush pads its OBJ
files with a NUL), CRLF line ends and blanks at a line's end are all text editors' and
exporters' noise: they are dropped here, before either reader looks at the file. What is
left is binary only when it holds a control byte no text has (NUL inside the text, or
another C0 control other than tab, line feed, vertical tab, form feed and carriage return);
the error names the first such byte's offset.
"""

from __future__ import annotations

import numpy as np

BOM = b"\xef\xbb\xbf"
# trailing NULs and blanks, and a DOS end-of-file mark (Ctrl-Z), one byte each
_PADDING = {bytes([b]) for b in b"\0 \t\r\n\x1a"}
_TEXT_CONTROLS = (9, 10, 11, 12, 13)
_BINARY = np.ones(256, bool)
_BINARY[32:] = False
_BINARY[list(_TEXT_CONTROLS)] = False
_BINARY[0x1A] = True  # Ctrl-Z only as trailing padding (dropped above), never inside the text


def content_span(data) -> tuple[int, int]:
    """(start, end) of the OBJ's text within `data` (bytes or an mmap): after a BOM, before
    trailing NULs and blanks. Looks at the ends only: no copy of the file."""
    start = len(BOM) if data[: len(BOM)] == BOM else 0
    end = len(data)
    while end > start and data[end - 1 : end] in _PADDING:
        end -= 1
    return start, end


def first_binary_byte(text: bytes) -> int | None:
    """The offset of the first byte no text file holds, or None: the test that decides
    binary-ness, over the content (content_span) only."""
    bad = np.flatnonzero(_BINARY[np.frombuffer(text, np.uint8)])
    return int(bad[0]) if len(bad) else None


def obj_content(data: bytes) -> tuple[bytes, int | None]:
    """(the text, with padding dropped, CRLF as LF and a final newline; the offset in `data`
    of its first binary byte, or None)."""
    start, end = content_span(data)
    text = data[start:end]
    bad = first_binary_byte(text)
    text = text.replace(b"\r\n", b"\n") + b"\n"
    return text, None if bad is None else bad + start
