"""The README's layout map is the tree: every path it lists exists, and every top-level package,
and every format and measurement package (formats/*/, lab/*/), is listed."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def layout_paths(readme: str) -> list[str]:
    """The first word of each line of the fenced block under '## Layout'."""
    section = readme.split("\n## Layout\n", 1)[1]
    block = re.search(r"^```text\n(.*?)^```", section, re.M | re.S)[1]
    return [line.split()[0] for line in block.splitlines() if line.strip()]


def packages(*folders: str) -> set[str]:
    return {f"{p.parent.relative_to(ROOT)}/" for f in folders for p in (ROOT / f).glob("*/__init__.py")}


def test_every_path_in_the_layout_map_exists():
    missing = [p for p in layout_paths((ROOT / "README.md").read_text()) if not (ROOT / p).exists()]
    assert missing == []


def test_every_package_is_in_the_layout_map():
    listed = set(layout_paths((ROOT / "README.md").read_text()))
    assert packages("polarbump_gl", "polarbump_gl/formats", "polarbump_gl/lab") - listed == set()


def test_the_map_reader_sees_a_missing_package():
    text = "x\n## Layout\n\n```text\nrender.py   the CLI\npolarbump_gl/scene/  data\n```\n"
    assert layout_paths(text) == ["render.py", "polarbump_gl/scene/"]
    assert "polarbump_gl/formats/gltf/" in packages("polarbump_gl/formats")
