"""Which of a command's options its run never reads: `python -m tests.options_probe SUBCOMMAND ARGS...`
parses ARGS with the command's own parser into a Namespace that notes every attribute read, runs
the command, and prints, as its last line, the JSON list of option names the run never looked at.
An option listed in --help but never read is silently ignored (tests/test_options.py).
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys

from polarbump_gl.cli.entry import run_entry
from polarbump_gl.cli.main import SUBCOMMANDS
from polarbump_gl.cli.options import PROG, Parser, build_render_parser

READ: set[str] = set()


class Recording(argparse.Namespace):
    """A Namespace that notes the names read from it (getattr with a default included)."""

    def __getattribute__(self, name):
        if not name.startswith("_"):
            READ.add(name)
        return super().__getattribute__(name)


def parser_for(command: str) -> tuple[argparse.ArgumentParser, object]:
    if command == "render":
        from polarbump_gl.cli import render

        return build_render_parser(), render.run_render
    module = importlib.import_module(SUBCOMMANDS[command][0])
    p = Parser(prog=f"{PROG} {command}")
    module.add_arguments(p)
    return p, module.run


def option_dests(p: argparse.ArgumentParser) -> dict[str, str]:
    """{dest: the option's longest name} of every option and argument but --help and a subcommand
    word (scaling's run/compare/...: argparse dispatches on it)."""
    skip = (argparse._HelpAction, argparse._SubParsersAction)
    return {
        a.dest: max(a.option_strings, key=len) if a.option_strings else a.dest
        for a in p._actions
        if not isinstance(a, skip)
    }


def probe(argv: list[str]) -> tuple[int, list[str]]:
    """Run `render.py ARGV` (ARGV[0] a subcommand, or "render") with a recording Namespace:
    (exit code, the options its run never read)."""
    command, rest = argv[0], argv[1:]
    p, run = parser_for(command)
    ns = p.parse_args(rest, namespace=Recording())
    READ.clear()  # argparse itself looked at every default
    code = run_entry(f"{PROG} {command}", lambda _: run(ns), [])
    return code, sorted(name for dest, name in option_dests(p).items() if dest not in READ)


def main(argv: list[str]) -> int:
    code, unread = probe(argv)
    print(json.dumps(unread))
    return code


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
