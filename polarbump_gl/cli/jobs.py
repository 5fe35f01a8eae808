"""Whole jobs as whole processes, beside pyrender and the floor (docs/jobs.md).

    python render.py jobs --json docs/jobs.json --doc docs/jobs.md    # ~10 min with --rounds 5
    python render.py jobs --no-big --rounds 3                          # the small jobs only
    python render.py jobs --from-json docs/jobs.json --doc docs/jobs.md   # the page again

pyrender's jobs need the `peers` extra (pip install -e ".[peers]"); without it they are left out.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import parse_json, read_input
from polarbump_gl.formats.schema import validate
from polarbump_gl.lab.jobs import run as jobs_run
from polarbump_gl.lab.jobs.report import RESULT, write_report
from polarbump_gl.lab.speed_error.peers import unavailable


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--json", type=Path, help="write the measurements here")
    ap.add_argument("--doc", type=Path, help="write the Markdown page here (e.g. docs/jobs.md)")
    ap.add_argument("--from-json", type=Path, help="no run: write --doc from this JSON")
    ap.add_argument("--rounds", type=int, default=5, help="counted rounds of every job (default 5)")
    ap.add_argument("--no-big", action="store_true", help="leave out the 1M-triangle OBJ and the 4096^2 glTF")
    ap.add_argument("--no-peers", action="store_true", help="leave out pyrender's jobs")
    ap.add_argument("--work", type=Path, default=jobs_run.default_work(), help="generated inputs (kept) and outputs")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per job")


def run(args) -> int:
    if args.from_json:
        if not args.doc:
            raise InputError("--from-json", "give --doc, the page to write")
        result = parse_json(read_input(args.from_json, "jobs result"), args.from_json, "jobs result")
        validate(result, RESULT, args.from_json)
        write_report(result, args.doc)
        print(f"wrote {args.doc}")
        return 0
    if args.rounds < 1:
        raise InputError("--rounds", f"expected at least 1, got {args.rounds}")
    peers = not args.no_peers
    if peers and (why := unavailable()) is not None:
        print(f"pyrender left out: {why}")
        peers = False
    result = jobs_run.run(args.work, args.rounds, peers, not args.no_big, args.timeout)
    for g in result["goals"]:
        ratio = f", ratio {g['ratio']:.2f} to {g['pair']}" if "ratio" in g else ""
        print(f"{g['goal']}: {g['median_s']:.2f} s{ratio}, met: {g.get('met')}")
    if args.json:
        jobs_run.write_json(result, args.json)
        print(f"wrote {args.json}")
    if args.doc:
        write_report(result, args.doc)
        print(f"wrote {args.doc}")
    return 0
