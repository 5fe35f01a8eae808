"""Input bookkeeping and atomic output writes.

Every file the process reads as input (meshes, MTL libraries, glTF buffers and images, normal,
height and base-colour maps) is noted here, and every output is written through `write_atomic`,
which refuses to replace a noted input. So no option, MTL line or batch item can make an
output overwrite what the user gave, whatever path spelling it uses. Outputs are written under
a temporary name and then renamed, so no partial file is ever left under the final name.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError

_READ: set[Path] = set()


def note_read(path) -> None:
    _READ.add(Path(path).resolve())


def is_input(path) -> bool:
    return Path(path).resolve() in _READ


def write_atomic(path, write: Callable[[Path], None]) -> Path:
    """write(tmp) fills a temporary file next to `path`, which then replaces `path`."""
    p = Path(path)
    if is_input(p):
        raise InputError(p, "refusing to overwrite an input file")
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(f".{p.name}.tmp{p.suffix}")
    try:
        write(tmp)
        tmp.replace(p)
    finally:
        tmp.unlink(missing_ok=True)
    return p


def save_npy(path, array: np.ndarray) -> Path:
    return write_atomic(path, lambda tmp: np.save(tmp, array))


def save_json(path, data) -> Path:
    return write_atomic(path, lambda tmp: tmp.write_text(json.dumps(data, indent=2) + "\n"))
