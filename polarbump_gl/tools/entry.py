"""The one place where an error becomes what the user sees: every entry point runs through
run_entry, so a PolarbumpError (InputError, ContextError) is one line on stderr with exit code 2,
never a traceback, and Ctrl-C is one line with exit code 130."""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable, Sequence

from polarbump_gl.errors import PolarbumpError


def run_entry(prog: str, body: Callable[[list[str]], int], argv: Sequence[str] | None = None) -> int:
    logging.basicConfig(format=f"{prog}: warning: %(message)s", level=logging.WARNING)
    logging.getLogger("trimesh").setLevel(logging.ERROR)  # its fallbacks log tracebacks as warnings
    try:
        return body(list(sys.argv[1:] if argv is None else argv))
    except PolarbumpError as err:
        print(f"{prog}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
