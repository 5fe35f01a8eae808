"""The package's layering: the import graph over polarbump_gl (imports inside functions and
modules named by string included) is a DAG; the core (everything but cli/ and lab/) imports
neither cli/ nor lab/, lab/ never imports cli/, and the default render loads no batch engine,
Ray or lab module."""

from __future__ import annotations

import ast
import json
import re
import subprocess
import sys
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

import polarbump_gl

ROOT = Path(polarbump_gl.__file__).resolve().parent
MAX_LINES = 400
# A longer module says why here.
LONG_OK: dict[str, str] = {}
# Lines of one function, `def` to its last line with its docstring: past this a function holds
# several steps that each deserve a name (the module cap above had pushed length into functions).
MAX_FUNCTION_LINES = 80
# "module.function" that must stay longer, and why (none today).
LONG_FUNCTIONS_OK: dict[str, str] = {}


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
    assert "polarbump_gl.cli.main" in order


CLI, LAB = "polarbump_gl.cli", "polarbump_gl.lab"
# polarbump_gl.__main__ is an entry point (`python -m polarbump_gl`), not a library module
ENTRY_POINTS = ("polarbump_gl.__main__",)


def _inside(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def _imports_into(packages: tuple[str, ...], of) -> dict[str, list[str]]:
    bad = {m: sorted(d for d in deps if any(_inside(d, p) for p in packages)) for m, deps in graph().items() if of(m)}
    return {m: d for m, d in bad.items() if d}


def test_the_core_imports_neither_cli_nor_lab():
    core = lambda m: not (_inside(m, CLI) or _inside(m, LAB) or m in ENTRY_POINTS)  # noqa: E731
    assert _imports_into((CLI, LAB), core) == {}


def test_lab_never_imports_cli():
    assert _imports_into((CLI,), lambda m: _inside(m, LAB)) == {}


def test_no_tools_grab_bag():
    assert not (ROOT / "tools").exists()


def test_default_render_loads_no_batch_ray_or_lab(tmp_path):
    """`python render.py`'s own modules, read from sys.modules after a real render."""
    code = (
        "import sys, json; from polarbump_gl.cli.main import main; "
        f"rc = main(['--size', '64x48', '-o', {str(tmp_path / 'f.png')!r}]); "
        "print(json.dumps([rc, sorted(sys.modules)]))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    rc, loaded = json.loads(out.stdout.strip().splitlines()[-1])
    assert rc == 0
    heavy = [m for m in loaded if _inside(m, LAB) or m.startswith(("polarbump_gl.cli.batch", "ray"))]
    assert heavy == []


def test_modules_are_short():
    long = {
        module_name(p): n
        for p in ROOT.rglob("*.py")
        if (n := len(p.read_text().splitlines())) > MAX_LINES and module_name(p) not in LONG_OK
    }
    assert long == {}


def long_functions(source: str, module: str, limit: int = MAX_FUNCTION_LINES) -> dict[str, int]:
    """{"module.function": lines} for each function (methods and nested ones too) over `limit`."""
    found = {}
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            lines = node.end_lineno - node.lineno + 1
            if lines > limit:
                found[f"{module}.{node.name}"] = lines
    return found


def test_functions_are_short():
    long = {
        name: n
        for p in ROOT.rglob("*.py")
        for name, n in long_functions(p.read_text(), module_name(p)).items()
        if name not in LONG_FUNCTIONS_OK
    }
    assert long == {}


def test_the_function_check_counts_def_to_last_line():
    body = "".join(f"        x{i} = {i}\n" for i in range(MAX_FUNCTION_LINES))  # with its def: one too many
    source = f"class C:\n    def long(self):\n{body}\n    def short(self):\n        pass\n"
    assert long_functions(source, "m") == {"m.long": MAX_FUNCTION_LINES + 1}
    assert long_functions(source, "m", MAX_FUNCTION_LINES + 1) == {}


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
