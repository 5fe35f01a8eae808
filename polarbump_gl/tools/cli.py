"""render.py and `python -m polarbump_gl`: the render command and its subcommands.

python render.py                         # default scene, both methods, into out/
python render.py --mesh m.obj --method polar -o m.png
python render.py SUBCOMMAND --help       # compare, and the others listed below
"""

from __future__ import annotations

import argparse
import importlib
import sys

from polarbump_gl.tools import render_cmd
from polarbump_gl.tools.entry import run_entry
from polarbump_gl.tools.options import PROG, Parser, build_render_parser

# Each subcommand is a module with add_arguments(parser) and run(args) -> int, imported only when
# asked for, so the default render does not pay for the bench, the preview or the batch runner.
SUBCOMMANDS = {
    "compare": ("polarbump_gl.tools.compare", "GL frames against the float64 NumPy reference"),
    "preview": ("polarbump_gl.tools.preview", "interactive window: orbit, switch methods, difference view"),
    "batch": ("polarbump_gl.tools.batch", "render many scenes, methods and turntables from one JSON list"),
    "isa": ("polarbump_gl.tools.isa_cmd", "every method's AMD GPU code from Mesa's RADV/ACO on a null device"),
    "bench": (
        "polarbump_gl.tools.bench.cli",
        "speed against error: every method timed and checked against the reference",
    ),
}


def _dispatch(argv: list[str]) -> int:
    if argv and argv[0] in SUBCOMMANDS:
        module = importlib.import_module(SUBCOMMANDS[argv[0]][0])
        p = Parser(
            prog=f"{PROG} {argv[0]}", description=module.__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
        )
        module.add_arguments(p)
        return module.run(p.parse_args(argv[1:]))

    args = build_render_parser({name: desc for name, (_, desc) in SUBCOMMANDS.items()}).parse_args(argv)
    return render_cmd.run_render(args)


def main(argv=None) -> int:
    return run_entry(PROG, _dispatch, list(sys.argv[1:] if argv is None else argv))
