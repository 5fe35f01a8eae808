"""The tables of docs/hard_cases.md: for each case what goes wrong in the naive formula, what
polarbump_gl does about it, and a summary of what it measured (the case records, registry.py)."""

from __future__ import annotations

import re
from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.lab.hard_cases.registry import CASES
from polarbump_gl.lab.method_roles import SAFE_POLAR

# the cases with a row in the table (the others have their own table)
ROWS = [c for c in CASES.values() if c.summary is not None]


def markdown_table(results: dict) -> str:
    lines = [
        "| case | what goes wrong in the naive formula | what polarbump_gl does | measured (command) |",
        "| --- | --- | --- | --- |",
    ]
    for case in ROWS:
        if case.key not in results:
            continue
        cmd = f"`python render.py hard-cases --case {case.key}`"
        cells = [f"{case.key}. {case.title}", case.naive, case.ours, case.summary(results[case.key])]
        cells = [c.replace("|", "\\|") for c in cells]  # |x| inside a table cell
        lines.append(f"| {' | '.join(cells)} ({cmd}) |")
    return "\n".join(lines)


def methods_markdown(table: dict) -> str:
    lines = [
        f"| scene | {SAFE_POLAR} axis A (min angle to a vertex normal) | visible px within 2 deg of +-A | method | "
        "implementation max / p99.9 | method (vs tbn) max / p99.9 |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for scene, row in table.items():
        ax = row["axis"]
        first = True
        for m, v in row.items():
            if m == "axis":
                continue
            head = (
                (
                    f"| {scene} | ({', '.join(f'{x:.3f}' for x in ax['axis'])}) ({ax['min_angle_to_vertex_normal_deg']:.2f} deg) "
                    f"| {ax['visible_pixels_within_2deg_of_axis']} "
                )
                if first
                else "| | | "
            )
            first = False
            i, e = v["implementation"], v["method"]
            lines.append(f"{head}| {m} | {i['max']:.3f} / {i['p99_9']:.3f} | {e['max']:.3f} / {e['p99_9']:.3f} |")
    return "\n".join(lines)


_BEGIN, _END = "<!-- hard_cases table: begin -->", "<!-- hard_cases table: end -->"
_MBEGIN, _MEND = "<!-- hard_cases methods: begin -->", "<!-- hard_cases methods: end -->"


def update_doc(path: Path, results: dict) -> None:
    """Replace the generated tables between their markers in `path`."""
    text = path.read_text()
    for begin, end, body in (
        (_BEGIN, _END, markdown_table(results) if any(c.key in results for c in ROWS) else None),
        (_MBEGIN, _MEND, methods_markdown(results["methods"]) if "methods" in results else None),
    ):
        if body is None:
            continue
        pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
        if not pattern.search(text):
            raise InputError(path, f"markers {begin} ... {end} not found")
        block = f"{begin}\n{body}\n{end}"
        text = pattern.sub(lambda _m, block=block: block, text)
    write_atomic(path, lambda tmp: tmp.write_text(text))
