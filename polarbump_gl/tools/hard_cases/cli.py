"""The hard cases of the paper's formulas, measured: each case's figures, and docs/hard_cases.md.

python -m polarbump_gl.tools.hard_cases                 # every case's figures
python -m polarbump_gl.tools.hard_cases --case 4        # one case
python -m polarbump_gl.tools.hard_cases --doc docs/hard_cases.md   # and rewrite the doc's table
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from polarbump_gl.formats.files import write_atomic
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.tools.entry import run_entry
from polarbump_gl.tools.hard_cases.doc import ROWS, methods_markdown, update_doc
from polarbump_gl.tools.hard_cases.registry import CASES, run_cases

PROG = "python -m polarbump_gl.tools.hard_cases"


def _run(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", action="append", choices=list(CASES), help="a case to measure (repeatable; default: all)")
    ap.add_argument("--json", type=Path, help="also write every figure as JSON")
    ap.add_argument("--doc", type=Path, help="rewrite the generated tables in this markdown file")
    args = ap.parse_args(argv)
    if args.doc is not None and not args.doc.is_file():
        ap.error(f"--doc {args.doc}: no such file")
    if args.doc is not None and args.case:
        ap.error("--doc rewrites the whole table: run every case (leave out --case)")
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
    if args.doc:
        update_doc(args.doc, results)
        print(f"updated {args.doc}")
    return 0


def main(argv=None) -> int:
    return run_entry(PROG, _run, argv)
