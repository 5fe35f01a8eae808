"""The hard cases of the paper's formulas, measured: each case's figures, and docs/hard_cases.md.

python render.py hard-cases                            # every case's figures
python render.py hard-cases --case 4                   # one case
python render.py hard-cases --doc docs/hard_cases.md   # and rewrite the doc's table
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.lab.hard_cases.doc import ROWS, methods_markdown, update_doc
from polarbump_gl.lab.hard_cases.registry import CASES, run_cases


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--case", action="append", choices=list(CASES), help="a case to measure (repeatable; default: all)")
    ap.add_argument("--json", type=Path, help="also write every figure as JSON")
    ap.add_argument("--doc", type=Path, help="rewrite the generated tables in this markdown file")


def run(args: argparse.Namespace) -> int:
    if args.doc is not None and not args.doc.is_file():
        raise InputError(args.doc, "no such file (--doc rewrites an existing page)")
    if args.doc is not None and args.case:
        raise InputError("--doc", "rewrites the whole table: run every case (leave out --case)")
    names = args.case or list(CASES)
    renderer = Renderer()
    results = run_cases(renderer, names)
    for case in ROWS:
        if case.key in results:
            print(f"[{case.key}] {case.title}\n    {case.summary(results[case.key])}")
    if "methods" in results:
        print("[methods] GL bilinear, 160x120, levels = linear x 255\n" + methods_markdown(results["methods"]))
    if args.json:
        write_atomic(args.json, lambda tmp: tmp.write_text(json.dumps(results, indent=1, default=float)))
        print(f"wrote {args.json}")
    if args.doc:
        update_doc(args.doc, results)
        print(f"updated {args.doc}")
    return 0
