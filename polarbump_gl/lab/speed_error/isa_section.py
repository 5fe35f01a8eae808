"""The report's GPU-code section: docs/data/isa.json (`render.py isa --json`) beside a bench result.

    python render.py isa --section-from out/bench/bench.json [--doc docs/benchmark.md]
        # rewrites only that section of docs/benchmark.md and docs/img/bench_isa.png

report.py calls section() for `bench --docs`; the module's own command replaces the section in
place, so it can be refreshed after `render.py isa --json` without rerunning the timings.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import parse_json, read_input, write_atomic
from polarbump_gl.lab.isa import plot, report
from polarbump_gl.lab.speed_error.run import bench_scene
from polarbump_gl.methods.registry import METHODS

ISA_JSON = Path("docs/data/isa.json")
HEADING = "## GPU code: Mesa's ACO compiler for five AMD families"
PLOT = "bench_isa.png"
BEFORE = "## GPU: timer queries on a hardware GL"  # report.py puts the section just before this one


@cache
def _scene_flags(name: str) -> dict[str, str]:
    try:
        scene = bench_scene(name)
    except InputError:  # not a benchmark scene (a result made by hand): every method's default variant
        return {}
    out = {}
    for m in METHODS.values():
        flags = m.scene_flags(scene) if m.scene_flags else ()
        out[m.name] = "+".join((m.name, *flags))
    return out


def drawn(result: dict | None) -> dict[str, dict[str, str]]:
    """{scene: {method: the ISA variant key its mesh draws}} for the result's scenes."""
    return {s: _scene_flags(s) for s in (result or {}).get("scenes", {})}


def section(result: dict | None, isa_json: Path, img_dir: Path, source: str | None = None) -> str:
    if not isa_json.is_file():
        return f"No ISA figures: run `python render.py isa --json {isa_json}` (needs {report_install()})."
    isa = json.loads(isa_json.read_text())
    d = drawn(result)
    name = None
    if result and plot.plot(isa, result, d, img_dir / PLOT):
        name = f"img/{PLOT}"
    return report.section(isa, result, d, name, source)


def report_install() -> str:
    return "mesa-vulkan-drivers, libvulkan1 and glslang-tools"


def splice(doc: Path, body: str) -> None:
    """Replace the section under HEADING (up to the next '## ') in doc; where it has none, put it
    where report.py does, before the timer-query section (else at the end)."""
    text = doc.read_text()
    block = f"{HEADING}\n\n{body}\n"
    start = text.find(HEADING)
    if start >= 0:
        end = text.find("\n## ", start + len(HEADING))
        new = text[:start] + block + (text[end:] if end >= 0 else "")
    elif BEFORE in text:
        at = text.index(BEFORE)
        new = text[:at] + block + "\n" + text[at:]
    else:
        new = text.rstrip() + "\n\n" + block
    write_atomic(doc, lambda tmp: tmp.write_text(new))


def splice_from_bench(bench_json: Path, doc: Path, source: str | None = None) -> Path:
    """The GPU-code section of doc rewritten from a bench.json's times and errors and docs/data/isa.json."""
    result = parse_json(read_input(bench_json, "bench result"), bench_json, "bench result")
    cfg = result["meta"]["config"]
    source = source or f"a separate run (`{bench_json}`, {'x'.join(map(str, cfg['size']))}, {cfg['frames']} frames)"
    splice(doc, section(result, ISA_JSON, doc.parent / "img", source))
    return doc.parent / "img" / PLOT
