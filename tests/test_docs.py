"""The docs cite only what exists, name the commands that really regenerate them, and state their
claims with the tolerance the tests hold (issue 23, item 5)."""

import re
import shlex
from pathlib import Path

import pytest

from polarbump_gl.cli.main import SUBCOMMANDS
from tests.options_probe import parser_for

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", ROOT / "CONTRIBUTING.md", *sorted((ROOT / "docs").glob("*.md"))]
SUFFIX = re.compile(r"\.(py|md|json|png|glsl|obj|mtl|glb|gltf|sh|toml|npy|csv|ply|jpg|bin|frag|vert)$")
PLACEHOLDER = re.compile(r"[A-Z]{2,}")  # FILE.png, DIR/..., SCENE_METHOD.png, NAME_pars.glsl
SEARCHED = ("polarbump_gl", "shaders", "tests", "scripts", "docs", "assets", ".ci")
# Files the text says a command writes (they exist after it runs, not in the checkout), and the
# wheel's package-data folders (they exist in an installed wheel only).
WRITTEN = {
    "frame.png": "README: what -o frame writes",
    "diff.png": "README: what the preview script example saves",
    "demo.json": "README: where the reader saves the preview script example",
    "turn_000.png": "docs/conventions.md: a turntable's first frame",
    "turn_tbn_000.png": "docs/conventions.md: a turntable's first frame with several methods",
    "docs/data/bench_gpu.json": "written by .ci/gpu-report.sh on a GPU machine; no GPU run yet",
    "polarbump_gl/_shaders": "the wheel's copy of shaders/ (pyproject.toml)",
    "polarbump_gl/_assets": "the wheel's copy of assets/ (pyproject.toml)",
}


def cited(text: str):
    """Backticked words and link targets that look like paths: a known suffix, or a slash after
    a top-level folder of the checkout."""
    words = [m[1] for m in re.finditer(r"`([^`\s]+)`", text)]
    words += [m[1] for m in re.finditer(r"\]\(([^)\s#]+)\)", text)]
    for w in words:
        w = w.rstrip(".,;:")
        if w.startswith(("http", "-", "$", ".")) and not w.startswith((".ci/", "./")):
            continue
        top = w.split("/")[0]
        if SUFFIX.search(w) or ("/" in w and (ROOT / top).is_dir() and top not in ("out",)):
            yield w


def names_in_checkout() -> set[str]:
    return {p.name for top in SEARCHED for p in (ROOT / top).rglob("*") if ".venv" not in p.parts}


def resolves(path: str, doc: Path, names: set[str]) -> bool:
    if "::" in path:  # a pytest node id: the file, and the test in it
        file, test = path.split("::", 1)
        return (ROOT / file).is_file() and f"def {test.split('[')[0]}(" in (ROOT / file).read_text()
    if path.startswith("out/") or path in WRITTEN or PLACEHOLDER.search(path):
        return True  # an output, or a placeholder for the reader's own name
    if "*" in path:
        return any(ROOT.glob(path))
    bases = (ROOT, doc.parent, ROOT / "polarbump_gl", ROOT / "shaders")
    if any((base / path).exists() for base in bases):
        return True
    return "/" not in path and path in names  # a bare file name, e.g. `scene.frag`, `tangents.py`


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_cited_path_exists(doc):
    names = names_in_checkout()
    missing = sorted({p for p in cited(doc.read_text()) if not resolves(p, doc, names)})
    assert missing == []


def test_the_path_check_catches_a_missing_path(tmp_path):
    names = names_in_checkout()
    doc = tmp_path / "x.md"
    assert list(cited("see `polarbump_gl/opcost.py` and [m](docs/method.md)")) == [
        "polarbump_gl/opcost.py",
        "docs/method.md",
    ]
    assert not resolves("polarbump_gl/opcost.py", doc, names) and not resolves("reference.py", doc, names)
    assert resolves("polarbump_gl/lab/speed_error/opcost.py", doc, names) and resolves("scene.frag", doc, names)
    assert resolves("tests/test_docs.py::test_the_path_check_catches_a_missing_path", doc, names)
    assert not resolves("tests/test_docs.py::test_gone", doc, names)


# -- generated files name the command that regenerates them ----------------------------------------
GENERATED = {  # file: the command its header names
    "docs/benchmark.md": "python render.py bench --docs",
    "docs/hard_cases.md": "python render.py hard-cases --doc docs/hard_cases.md",
    "docs/scaling.md": "python render.py scaling",
    "assets/default.obj": "python scripts/make_assets.py",
    "assets/default.mtl": "python scripts/make_assets.py",
}


@pytest.mark.parametrize("path", list(GENERATED))
def test_generated_files_name_a_real_command(path):
    command = GENERATED[path]
    with open(ROOT / path) as f:
        head = "".join(f.readline() for _ in range(12))
    assert command in head
    words = shlex.split(command)
    assert words[0] == "python" and (ROOT / words[1]).is_file()
    if words[1] == "render.py":  # the subcommand and its options parse
        assert words[2] in SUBCOMMANDS
        parser, _ = parser_for(words[2])
        if words[2] != "scaling":  # scaling names its steps in its docstring
            parser.parse_args(words[3:])


def test_the_bench_report_writes_paths_that_exist():
    """docs/benchmark.md's fixed text comes from lab/speed_error/report.py: it must cite real files too."""
    source = (ROOT / "polarbump_gl/lab/speed_error/report.py").read_text()
    names = names_in_checkout()
    missing = [p for p in cited(source) if not resolves(p, ROOT / "docs/benchmark.md", names)]
    assert missing == []


# -- claims with their tolerance ---------------------------------------------------------------------
def test_the_preview_claim_states_the_tolerance_its_test_holds():
    from tests import test_preview

    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "equal `render.py`'s PNGs of the same camera, light and method to within one 8-bit level" in readme
    assert test_preview.TOL == 1


def test_contributing_names_every_file_with_slow_tests():
    slow = sorted(
        p.name for p in (ROOT / "tests").glob("test_*.py") if re.search(r"^@pytest\.mark\.slow", p.read_text(), re.M)
    )
    text = " ".join((ROOT / "CONTRIBUTING.md").read_text().split())
    line = re.search(r"`slow` is deselected by default: (.*?)\. All GL tests", text)[1]
    assert sorted(re.findall(r"`tests/(test_\w+\.py)`", line)) == slow
    assert "none yet" not in text
