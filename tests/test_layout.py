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


# Concept rules (they replace the 400-line module and 80-line function caps, which split files by
# length, not by what they hold): a file format, or one measurement of lab/, is one module or one
# package, never a family of siblings named by a common prefix (gltf.py beside gltf_data.py,
# jobs.py beside jobs_report.py); and no two modules of the tree are named for the same command.
CONCEPT_FOLDERS = ("formats", "formats/gltf", "formats/obj", "formats/maps", "formats/output", "lab")


def sibling_families(names: list[str]) -> dict[str, list[str]]:
    """{prefix: names} for each prefix before the first "_" that more than one name shares."""
    families: dict[str, list[str]] = {}
    for name in names:
        families.setdefault(name.split("_")[0], []).append(name)
    return {head: sorted(group) for head, group in families.items() if len(group) > 1}


def _members(folder: Path) -> list[str]:
    """The modules and subpackages of a folder, by name."""
    names = [p.stem for p in folder.glob("*.py") if p.stem != "__init__"]
    return names + [p.name for p in folder.iterdir() if (p / "__init__.py").is_file()]


def test_a_format_or_measurement_is_one_module_or_one_package():
    found = {f: fam for f in CONCEPT_FOLDERS if (fam := sibling_families(_members(ROOT / f)))}
    assert found == {}


def test_the_family_rule_sees_a_module_beside_its_siblings():
    assert sibling_families(["gltf", "gltf_data", "gltf_mesh", "loader"]) == {
        "gltf": ["gltf", "gltf_data", "gltf_mesh"]
    }
    assert sibling_families(["reader", "writer", "mesh_files"]) == {}


def test_a_command_word_names_one_command_module():
    """`render.py X` is cli/X, and inside cli/ no other module is called X; outside cli/ at most
    its measurement is (lab/isa/ for isa). There were three `bench` modules: cli/bench.py (the
    command), cli/batch/bench.py (batch-bench, now cli/batch/throughput.py) and lab/bench/ (now
    lab/speed_error/, named for what it measures)."""
    from polarbump_gl.cli.main import SUBCOMMANDS

    clashes = {}
    for word in SUBCOMMANDS:
        named = sorted(m for m in modules() if m.rpartition(".")[2] == word.replace("-", "_"))
        in_cli = [m for m in named if _inside(m, CLI)]
        if len(in_cli) > 1 or len(named) - len(in_cli) > 1:
            clashes[word] = named
    assert clashes == {}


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
