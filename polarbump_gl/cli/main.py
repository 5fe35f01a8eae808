"""render.py and `python -m polarbump_gl`: the render command and its subcommands.

python render.py                         # default scene, both methods, into out/
python render.py --mesh m.obj --method polar -o m.png
python render.py SUBCOMMAND --help       # compare, and the others listed below
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import shlex
import sys
from pathlib import Path

from polarbump_gl.cli import render
from polarbump_gl.cli.entry import run_entry
from polarbump_gl.cli.options import PROG, Parser, build_render_parser

# Each subcommand is a module with add_arguments(parser) and run(args) -> int, imported only when
# asked for, so the default render does not pay for the bench, the preview or the batch runner.
SUBCOMMANDS = {
    "compare": ("polarbump_gl.cli.compare", "GL frames against the float64 NumPy reference"),
    "preview": ("polarbump_gl.cli.preview", "interactive window: orbit, switch methods, difference view"),
    "batch": ("polarbump_gl.cli.batch", "render many scenes, methods and turntables from one JSON list"),
    "bench": ("polarbump_gl.cli.bench", "speed against error: every method timed and checked against the reference"),
    "hard-cases": (
        "polarbump_gl.cli.hard_cases",
        "the paper's formulas on their hard cases, measured (docs/hard_cases.md)",
    ),
    "validate": ("polarbump_gl.cli.validate", "the normal-tangent validation scene: quads against the real hemisphere"),
    "heightmap": ("polarbump_gl.cli.heightmap", "bake a height map into a tangent-space normal map"),
    "scaling": ("polarbump_gl.cli.scaling", "how each cost grows with the mesh and the map (docs/scaling.md)"),
    "isa": ("polarbump_gl.cli.isa", "every method's AMD GPU code from Mesa's RADV/ACO on a null device"),
    "jobs": ("polarbump_gl.cli.jobs", "whole jobs as whole processes, beside pyrender and the floor (docs/jobs.md)"),
    "batch-bench": (
        "polarbump_gl.cli.batch.throughput",
        "frames per second of batch, local and Ray engines (docs/batch.md)",
    ),
}


def unknown_subcommand(word: str) -> str:
    from polarbump_gl.formats.loader import MESH_SUFFIXES

    near = difflib.get_close_matches(word, SUBCOMMANDS, n=1)
    hint = f"did you mean {near[0]}? " if near else ""
    if Path(word).suffix.lower() in MESH_SUFFIXES:  # `render.py model.glb`: the mesh needs its option
        hint = f"a mesh is given with --mesh ({PROG} --mesh {shlex.quote(word)}); "
    return f"unknown subcommand {word!r}; {hint}choose from {', '.join(SUBCOMMANDS)}"


def _dispatch(argv: list[str]) -> int:
    if argv and argv[0] in SUBCOMMANDS:
        module = importlib.import_module(SUBCOMMANDS[argv[0]][0])
        p = Parser(
            prog=f"{PROG} {argv[0]}", description=module.__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
        )
        module.add_arguments(p)
        return module.run(p.parse_args(argv[1:]))

    parser = build_render_parser({name: desc for name, (_, desc) in SUBCOMMANDS.items()})
    if argv and not argv[0].startswith("-"):  # the render command takes no word: a misspelt subcommand
        parser.error(unknown_subcommand(argv[0]))
    args = parser.parse_args(argv)
    return render.run_render(args)


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    prog = f"{PROG} {argv[0]}" if argv and argv[0] in SUBCOMMANDS else PROG  # errors name the subcommand
    return run_entry(prog, _dispatch, argv)
