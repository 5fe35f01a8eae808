"""The package's layering: the import graph over polarbump_gl (imports inside functions and
modules named by string included) is a DAG, and only tools/ imports tools/."""

from __future__ import annotations

import ast
import re
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

import polarbump_gl

ROOT = Path(polarbump_gl.__file__).resolve().parent
MAX_LINES = 400
# A longer module says why here.
LONG_OK: dict[str, str] = {}


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in ROOT.rglob("*.py")}


def imports_of(path: Path, known: set[str]) -> set[str]:
    """Every polarbump_gl module `path` imports, at any depth, or names as a whole string."""
    found: set[str] = set()

    def add(name: str) -> None:
        while name and name not in known:
            name = name.rpartition(".")[0]
        if name and name != "polarbump_gl":
            found.add(name)

    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                add(a.name)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for a in node.names:
                full = f"{node.module}.{a.name}"
                add(full if full in known else node.module)
        elif isinstance(node, ast.Constant) and node.value in known:  # importlib or `python -m` by name
            add(node.value)
    found.discard(module_name(path))
    return found


def graph() -> dict[str, set[str]]:
    mods = modules()
    known = set(mods)
    return {name: imports_of(path, known) for name, path in mods.items()}


def test_no_relative_imports():
    rel = [str(p) for p in ROOT.rglob("*.py") if re.search(r"^\s*from \.", p.read_text(), re.M)]
    assert rel == []


def test_import_graph_is_a_dag():
    g = graph()
    try:
        order = list(TopologicalSorter(g).static_order())
    except CycleError as err:
        raise AssertionError(f"import cycle: {' -> '.join(err.args[1])}") from None
    assert "polarbump_gl.tools.cli" in order


def test_only_tools_import_tools():
    # polarbump_gl.__main__ is an entry point (`python -m polarbump_gl`), not a library module
    entry_points = ("polarbump_gl.tools", "polarbump_gl.__main__")
    bad = {
        m: sorted(d for d in deps if d.startswith("polarbump_gl.tools"))
        for m, deps in graph().items()
        if not m.startswith(entry_points)
    }
    assert {m: d for m, d in bad.items() if d} == {}


def test_modules_are_short():
    long = {
        module_name(p): n
        for p in ROOT.rglob("*.py")
        if (n := len(p.read_text().splitlines())) > MAX_LINES and module_name(p) not in LONG_OK
    }
    assert long == {}


def test_every_subpackage_is_in_the_wheel():
    """pyproject.toml lists the packages by hand (the data folders are mapped in beside them)."""
    import tomllib

    listed = set(tomllib.loads((ROOT.parent / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {module_name(p.parent / "__init__.py") for p in ROOT.rglob("__init__.py")}
    assert found - listed == set()


def test_subpackages_are_layered():
    """The same graph between subpackages (top-level modules count as their own layer) is a DAG
    too: geometry may use scene's Mesh only because scene uses nothing of geometry."""
    layer = {}
    for m, deps in graph().items():
        top = m.split(".")[1] if m.count(".") else m
        for d in deps:
            other = d.split(".")[1]
            if other != top:
                layer.setdefault(top, set()).add(other)
    try:
        list(TopologicalSorter(layer).static_order())
    except CycleError as err:
        raise AssertionError(f"subpackage cycle: {' -> '.join(err.args[1])}") from None
