"""Input bookkeeping, bounded reads and atomic output writes: the boundary with the file system.

Every file the process reads as input (meshes, MTL libraries, glTF buffers and images, normal,
height and base-colour maps, batch lists) is noted here, and every output is written through
`write_atomic`, which refuses to replace a noted input. So no option, MTL line or batch item can
make an output overwrite what the user gave, whatever path spelling it uses. Outputs are written
under a unique temporary name in the same folder and then renamed, so no partial file is ever
left under the final name, and the temporary one is removed whatever happens.

Reads go through `check_input` / `read_input`: only a regular file is opened (a named pipe
would block forever, /dev/zero never ends), its size is checked before it is read, and a name
longer than the file system allows is refused in words. Every OS error on a user's path
becomes an InputError naming the path.
"""

from __future__ import annotations

import json
import os
import re
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError

_READ: set[Path] = set()
_UMASK = os.umask(0o022)
os.umask(_UMASK)

NAME_MAX = 255  # bytes per path component (ext4, XFS, btrfs, APFS, NTFS in UTF-16 units)
PATH_MAX = 4096  # bytes in a whole path (Linux PATH_MAX)
MAX_INPUT_BYTES = 2 << 30  # 2 GiB: larger than any mesh, buffer or texture this renderer can upload
MAX_JSON_BYTES = 256 << 20  # a glTF's JSON, a batch list
MAX_JSON_DEPTH = 64  # glTF needs 7 levels, a batch list 4


def resolved(path) -> Path:
    try:
        return Path(path).resolve()
    except (OSError, RuntimeError):  # a symlink loop, a name too long
        return Path(os.path.abspath(path))


def note_read(path) -> None:
    _READ.add(resolved(path))


def is_input(path) -> bool:
    return resolved(path) in _READ


def check_name(path) -> Path:
    """The path, or an InputError when a component or the whole is longer than the OS allows."""
    p = Path(path)
    raw = os.fsencode(p)
    if not raw:
        raise InputError("''", "empty path")
    if len(raw) > PATH_MAX:
        raise InputError(p, f"path is {len(raw)} bytes long; the limit is {PATH_MAX}")
    for part in p.parts:
        n = len(os.fsencode(part))
        if n > NAME_MAX:
            raise InputError(p, f"a file name in this path is {n} bytes long; the limit is {NAME_MAX}")
    return p


def is_regular(path) -> bool:
    """True for an existing regular file; never raises, never opens (a FIFO would block)."""
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


_KINDS = (
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a named pipe"),
    (stat.S_ISSOCK, "a socket"),
)


def file_kind(mode: int) -> str:
    """What a file that is not a regular file or a directory is, in words."""
    return next((name for test, name in _KINDS if test(mode)), "a special file")


def check_input(path, what: str = "file") -> Path:
    """An existing regular file of at most MAX_INPUT_BYTES, noted as an input; else an InputError."""
    p = check_name(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise InputError(p, "no such file") from None
    except OSError as err:
        raise InputError(p, f"cannot open {what} ({err.strerror or err})") from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError(p, f"is a directory; give a {what}")
    if not stat.S_ISREG(st.st_mode):
        raise InputError(p, f"not a regular file ({file_kind(st.st_mode)}); give a {what} on disk")
    if st.st_size > MAX_INPUT_BYTES:
        raise InputError(p, f"{what} is {st.st_size} bytes; the limit is {MAX_INPUT_BYTES}")
    note_read(p)
    return p


def read_input(path, what: str = "file", limit: int = MAX_INPUT_BYTES) -> bytes:
    p = check_input(path, what)
    try:
        with open(p, "rb") as f:
            # read(n) allocates n bytes up front: ask for the file's own size (plus one, to see
            # growth), not the 2 GiB limit, and read on only if it grew since
            want = min(limit, os.fstat(f.fileno()).st_size) + 1
            data = f.read(want)
            if len(data) == want and want <= limit:
                data += f.read(limit + 1 - want)
    except OSError as err:
        raise InputError(p, f"cannot read {what} ({err.strerror or err})") from None
    if len(data) > limit:
        raise InputError(p, f"{what} is more than {limit} bytes")
    return data


_STRING = re.compile(rb'"(?:[^"\\]|\\.)*"', re.S)


def json_depth(text: bytes) -> int:
    """How deep brackets nest in JSON text, strings skipped; a linear scan, no recursion."""
    b = np.frombuffer(_STRING.sub(b'""', text), dtype=np.uint8)
    step = np.isin(b, (ord("["), ord("{"))).astype(np.int64) - np.isin(b, (ord("]"), ord("}")))
    return int(np.cumsum(step).max(initial=0))


def parse_json(data: bytes, source, what: str = "JSON") -> object:
    """JSON bytes as Python objects, nesting bounded by MAX_JSON_DEPTH before parsing."""
    if len(data) > MAX_JSON_BYTES:
        raise InputError(source, f"{what} is {len(data)} bytes; the limit is {MAX_JSON_BYTES}")
    depth = json_depth(data)
    if depth > MAX_JSON_DEPTH:
        raise InputError(source, f"{what} nests {depth} levels deep; the limit is {MAX_JSON_DEPTH}")
    try:
        return json.loads(data.decode("utf-8-sig"), parse_constant=_no_constant)
    except UnicodeDecodeError:
        raise InputError(source, f"{what} is not UTF-8 text") from None
    except json.JSONDecodeError as err:
        raise InputError(source, f"not valid {what} ({err})") from None
    except ValueError as err:  # NaN, Infinity, a number too long to convert
        raise InputError(source, f"not valid {what} ({err})") from None


def _no_constant(name: str):
    raise ValueError(f"{name} is not a JSON number")


def file_in_the_way(path) -> Path | None:
    """The nearest existing part of `path` (itself or a folder above it) when it is not a folder:
    what makes a folder there impossible to use or create. None when nothing is in the way."""
    for part in (Path(path), *Path(path).parents):
        if os.path.lexists(part):
            return None if os.path.isdir(part) else part
    return None


def output_folder(path, create: bool = True) -> Path:
    """The one rule for every folder outputs go into (bench --out, compare -o, batch --out,
    preview --shots, validate --images, a folder -o): a name the OS allows, no file standing at
    it or at a folder above it, created when missing. Anything else is a one-line InputError,
    raised before anything is rendered (with create=False, to check before the work starts)."""
    p = check_name(path)
    blocker = file_in_the_way(p)
    if blocker == p:
        raise InputError(p, "is a file, not a folder; give a folder for the outputs")
    if blocker is not None:
        raise InputError(p, f"cannot write: {blocker} is a file, not a folder")
    if create:
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise InputError(p, f"cannot create the folder ({err.strerror or err})") from None
    return p


def write_atomic(path, write: Callable[[Path], object]) -> Path:
    """write(tmp) fills a temporary file next to `path`, which then replaces `path`.

    The temporary name is unique, short (it cannot exceed NAME_MAX when the final name does not)
    and ends in the final suffix, so writers that add a suffix (np.save) leave nothing behind.
    """
    p = check_name(path)
    if is_input(p):
        raise InputError(p, "refusing to overwrite an input file")
    if os.path.isdir(p):
        raise InputError(p, "is a folder; give a file name")
    if os.path.lexists(p) and not is_regular(p):
        raise InputError(p, "refusing to replace something that is not a regular file (a pipe, device or link)")
    tmp = None
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=".pb-", suffix=f".tmp{p.suffix[:16]}", dir=p.parent)
        os.close(fd)
        tmp = Path(name)
        write(tmp)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; an output gets the usual mode
        tmp.replace(p)
    except FileExistsError:
        raise InputError(p, "cannot write: a file stands where a folder of this path should be") from None
    except NotADirectoryError:
        raise InputError(p, "cannot write: a part of this path is a file, not a folder") from None
    except OSError as err:
        raise InputError(p, f"cannot write ({err.strerror or err})") from None
    finally:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
    return p


def save_json(path, data) -> Path:
    return write_atomic(path, lambda tmp: tmp.write_text(json.dumps(data, indent=2) + "\n"))
