"""How each cost grows with the mesh and the map: the table in docs/scaling.md.

    python render.py scaling run --json out/scaling.json       # the table (~5 min)
    python render.py scaling compare --json out/compare.json   # parsers and PNG decoders
    python render.py scaling goals --baseline DIR --json out/goals.json
    python render.py scaling report out/*.json -o docs/scaling.md

lab/scaling/run.py measures (each case in a child process of its own); this is its command line.
"""

from __future__ import annotations

import argparse
import os
import tempfile

from polarbump_gl.lab.scaling import run as scaling_run


def add_arguments(ap: argparse.ArgumentParser) -> None:
    sub = ap.add_subparsers(dest="cmd", required=True)
    work = os.path.join(tempfile.gettempdir(), "polarbump_scaling")
    for name, fn in (
        ("run", scaling_run.cmd_run),
        ("compare", scaling_run.cmd_compare),
        ("goals", scaling_run.cmd_goals),
    ):
        p = sub.add_parser(name)
        p.add_argument("--work", default=work, help="where the generated meshes and maps are kept (reused)")
        p.add_argument("--json", required=True)
        p.add_argument("--timeout", type=float, default=300.0)
        p.set_defaults(fn=fn)
        if name == "run":
            p.add_argument("--sizes", default="10k,100k,1M,4M")
        if name == "compare":
            p.add_argument("--sizes", default="100k,1M")
            p.add_argument("--repeats", type=int, default=3)
        if name == "goals":
            p.add_argument("--baseline", required=True, help="a checkout of the baseline commit with its own .venv")
            p.add_argument("--repeats", type=int, default=7)
            p.add_argument("--big-repeats", type=int, default=3)
    p = sub.add_parser("report")
    p.add_argument("inputs", nargs="+")
    p.add_argument("-o", "--output", default="docs/scaling.md")
    p.set_defaults(fn=scaling_run.cmd_report)


def run(args: argparse.Namespace) -> int:
    return args.fn(args)
