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
    """setup.py finds the packages (find_packages), which sees only folders with an __init__.py:
    a folder of modules without one would be left out of the wheel."""
    missing = sorted(
        str(d.relative_to(ROOT.parent))
        for d in {p.parent for p in ROOT.rglob("*.py")}
        if not (d / "__init__.py").is_file() and "__pycache__" not in d.parts
    )
    assert missing == sorted(NOT_PACKAGES)


# folders of .py files that are not packages, and why
NOT_PACKAGES = {
    "polarbump_gl/lab/jobs/scripts": "scripts lab/jobs/run.py runs as files from the checkout (not in the wheel)"
}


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


METHODS_PKG = "polarbump_gl.methods"


def method_folder(module: str) -> str | None:
    """The method folder a module belongs to (polarbump_gl.methods.NAME...), or None."""
    parts = module.split(".")
    if len(parts) >= 3 and parts[:2] == ["polarbump_gl", "methods"] and (ROOT / "methods" / parts[2]).is_dir():
        return parts[2]
    return None


def test_method_folders_are_self_contained():
    """A method folder imports the shared core (methods/record.py, shared_kernels.py,
    attributes.py, geometry, scene, vectors), never another method's folder, nor what sits above
    the methods (gl, reference, formats, cli, lab)."""
    above = ("polarbump_gl.gl", "polarbump_gl.reference", "polarbump_gl.formats", CLI, LAB)
    bad = {}
    for m, deps in graph().items():
        own = method_folder(m)
        if own is None:
            continue
        wrong = sorted(d for d in deps if method_folder(d) not in (None, own) or any(_inside(d, a) for a in above))
        if wrong:
            bad[m] = wrong
    assert bad == {}
    assert {method_folder(m) for m in graph()} - {None} == {
        p.parent.name for p in (ROOT / "methods").glob("*/record.py")
    }  # every folder with a record is seen by this check


# Where a method's name may be written: its own folder, the tests, and the CLI's default
# --method values. The lab and the CLI choose methods by their records' tags (methods/record.py
# TAGS; methods.registry.tagged), so a new method reaches them without an edit there.
DEFAULT_METHOD_OPTIONS = ("default",)  # add_argument(..., default="tbn,polar")
# Modules of lab/ and cli/ that still name methods, and why: none (issue 26 moved them to roles, lab/method_roles.py).
NAMES_PENDING: dict[str, str] = {}


def _named_methods(path: Path, names: set[str]) -> list[str]:
    """Method names written in a module's code (not its docstrings or comments): a string equal
    to a name, a comma list holding one, a name in `backticks` (the reports' prose) or a
    hyphenated name anywhere in a string. The CLI's default --method values are allowed."""
    tree = ast.parse(path.read_text())
    module = module_name(path) if path.is_relative_to(ROOT) else path.stem
    docstrings = {
        id(n.body[0].value)
        for n in ast.walk(tree)
        if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
        and n.body
        and isinstance(n.body[0], ast.Expr)
        and isinstance(n.body[0].value, ast.Constant)
    }
    allowed = {
        id(k.value)
        for n in ast.walk(tree)
        if isinstance(n, ast.Call)
        for k in n.keywords
        if k.arg in DEFAULT_METHOD_OPTIONS and _inside(module, CLI)
    } | {  # DEFAULT_METHOD = "polar": a command's default, named as one
        id(n.value)
        for n in tree.body
        if isinstance(n, ast.Assign)
        and _inside(module, CLI)
        and all(isinstance(x, ast.Name) and x.id.startswith("DEFAULT") for x in n.targets)
    }
    hyphenated = {n for n in names if "-" in n}
    found = []
    for n in ast.walk(tree):
        if not (isinstance(n, ast.Constant) and isinstance(n.value, str)) or id(n) in docstrings | allowed:
            continue
        s = n.value
        items = set(s.split(",")) if re.fullmatch(r"[\w.-]+(,[\w.-]+)*", s) else set()  # "tbn,polar", not prose
        hits = (items & names) | {m for m in names if f"`{m}`" in s} | {m for m in hyphenated if m in s}
        found += [f"{module}:{n.lineno}: {m}" for m in sorted(hits)]
    return found


def _modules_naming_methods() -> dict[str, list[str]]:
    from polarbump_gl.methods.registry import METHODS

    names = set(METHODS)
    out: dict[str, list[str]] = {}
    for p in sorted((ROOT / "lab").rglob("*.py")) + sorted((ROOT / "cli").rglob("*.py")):
        hits = _named_methods(p, names)
        if hits:
            out[module_name(p)] = hits
    return out


def test_no_method_name_in_lab_or_cli():
    """Outside polarbump_gl/methods/ the lab and the CLI name no method (the host shaders neither:
    tests/test_method_records.py), but for the CLI's default --method values."""
    named = _modules_naming_methods()
    assert {m: h for m, h in named.items() if m not in NAMES_PENDING} == {}
    assert sorted(m for m in NAMES_PENDING if m not in named) == []  # a module fixed leaves the list


def test_the_name_check_sees_names(tmp_path):
    """Not vacuous: each form it looks for is found, and a docstring or a default is not."""
    src = (
        '"""tbn in a docstring."""\n'
        'A = "tbn"\nB = "tbn,polar"\nC = f"faster than `tbn-world`"\nD = "x polar-world-lean y"\n'
        'E = "flat shading"\n'
    )
    f = tmp_path / "m.py"
    f.write_text(src)
    got = [h.split(": ")[1] for h in _named_methods(f, {"tbn", "polar", "tbn-world", "polar-world-lean", "flat"})]
    assert sorted(got) == ["polar", "polar-world-lean", "tbn", "tbn", "tbn-world"]
