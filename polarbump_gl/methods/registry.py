"""The normal-mapping methods, discovered: every folder under polarbump_gl/methods/ with a
record.py is a method (or, as polar-lut, a family of variants), and its record.py's `METHODS`
says everything it is (record.py of this package: Method). No list names them.

Folders outside the package join them when their parent folders are named in the environment
variable POLARBUMP_METHOD_PATH (os.pathsep between folders): each such folder is searched as
part of the polarbump_gl.methods package, so a method there is written exactly as one here
(`from polarbump_gl.methods.NAME import kernels`). Adding a method: docs/adding_a_method.md.
"""

from __future__ import annotations

import difflib
import importlib
import os
from pathlib import Path

import polarbump_gl.methods as _package
from polarbump_gl.errors import InputError
from polarbump_gl.methods.record import Method

METHOD_PATH_ENV = "POLARBUMP_METHOD_PATH"
BUILTIN_ROOT = Path(_package.__file__).resolve().parent


def method_roots() -> list[Path]:
    """The folders whose subfolders are searched for methods: the package's own, then each
    folder POLARBUMP_METHOD_PATH names."""
    extra = [Path(p).resolve() for p in os.environ.get(METHOD_PATH_ENV, "").split(os.pathsep) if p]
    return [BUILTIN_ROOT, *extra]


def method_folders(roots: list[Path]) -> dict[str, Path]:
    """{folder name: folder} for every subfolder with a record.py; a name twice is an error."""
    found: dict[str, Path] = {}
    for root in roots:
        for folder in sorted(p.parent for p in root.glob("*/record.py")):
            if folder.name in found:
                raise InputError(
                    METHOD_PATH_ENV, f"method folder {folder.name} is in both {found[folder.name].parent} and {root}"
                )
            found[folder.name] = folder
    return found


def discover(roots: list[Path] | None = None) -> dict[str, Method]:
    """{name: record} of every method in `roots` (default method_roots()), in the records' order."""
    roots = method_roots() if roots is None else roots
    for root in roots[1:] if roots and roots[0] == BUILTIN_ROOT else roots:
        if str(root) not in _package.__path__:
            _package.__path__.append(str(root))  # the folders' modules import as polarbump_gl.methods.NAME
    records: list[Method] = []
    for name, folder in method_folders(roots).items():
        try:
            records += importlib.import_module(f"polarbump_gl.methods.{name}.record").METHODS
        except Exception as err:  # noqa: BLE001 - an outside method's record.py, named in one line
            if folder.parent == BUILTIN_ROOT:
                raise
            raise InputError(folder / "record.py", f"cannot load the method: {type(err).__name__}: {err}") from err
    names = [m.name for m in records]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise InputError(METHOD_PATH_ENV, f"method name(s) declared twice: {', '.join(twice)}")
    chunks: dict[str, Path] = {}
    for m in records:
        if chunks.setdefault(m.define, m.chunk) != m.chunk:
            raise InputError(METHOD_PATH_ENV, f"{m.define} names two GLSL files: {chunks[m.define]} and {m.chunk}")
    return {m.name: m for m in sorted(records, key=lambda m: m.order)}


# A bad POLARBUMP_METHOD_PATH must not break `import polarbump_gl`: the built-in methods load, and
# the error is raised where methods are used (get_method, and every command at its start).
PATH_ERROR: InputError | None = None
try:
    METHODS: dict[str, Method] = discover()
except InputError as _err:
    PATH_ERROR = _err
    METHODS = discover([BUILTIN_ROOT])


def check_method_path() -> None:
    """Raise POLARBUMP_METHOD_PATH's problem, if it had one (one line, via the commands' entry)."""
    if PATH_ERROR is not None:
        raise PATH_ERROR


_CHUNKS = {m.define: m.chunk for m in METHODS.values()}


def method_chunk(defines: tuple[str, ...]) -> Path | None:
    """The GLSL file of the method whose METHOD_* define is among `defines` (None: no method)."""
    return next((_CHUNKS[d] for d in defines if d in _CHUNKS), None)


def tagged(*tags: str) -> list[Method]:
    """The methods carrying every one of `tags` (record.TAGS), in list order."""
    return [m for m in METHODS.values() if m.has(*tags)]


def get_method(name: str) -> Method:
    check_method_path()
    try:
        return METHODS[name]
    except KeyError:
        near = difflib.get_close_matches(name, [*METHODS, "all"], n=1)
        hint = f"did you mean {near[0]}? " if near else ""
        raise InputError("--method", f"unknown method {name!r}; {hint}choose from {', '.join(METHODS)}, all") from None


def parse_methods(spec: str) -> list[Method]:
    """'tbn', 'tbn,polar' or 'all'."""
    if spec == "all":
        return list(METHODS.values())
    names = [s.strip() for s in spec.split(",") if s.strip()]
    if not names:
        raise InputError("--method", "empty method list")
    return [get_method(n) for n in dict.fromkeys(names)]
