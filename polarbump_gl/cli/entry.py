"""The one place where an error becomes what the user sees: every entry point runs through
run_entry, so a PolarbumpError (InputError, ContextError) is one line on stderr with exit code 2,
never a traceback, Ctrl-C is one line with exit code 130, and a reader that closes the pipe
early (`render.py compare | head`) ends the run quietly with 141, as SIGPIPE would."""

from __future__ import annotations

import logging
import os
import signal
import sys
import threading
import warnings
from collections.abc import Callable, Sequence

from polarbump_gl.budget import out_of_memory
from polarbump_gl.errors import PolarbumpError, one_line
from polarbump_gl.methods.registry import check_method_path


class _OneLine(logging.Formatter):
    def format(self, record):
        return one_line(super().format(record))


def _say(prog: str, text: str) -> None:
    line = one_line(f"{prog}: {text}")
    enc = getattr(sys.stderr, "encoding", None) or "utf-8"
    print(line.encode(enc, "backslashreplace").decode(enc), file=sys.stderr)


def _warn(message, category, filename, lineno, file=None, line=None):
    """A library's Python warning (Pillow on a truncated file, say) as one warning line."""
    logging.getLogger("polarbump_gl").warning("%s", message)


def run_entry(prog: str, body: Callable[[list[str]], int], argv: Sequence[str] | None = None) -> int:
    handler = logging.StreamHandler()
    handler.setFormatter(_OneLine(f"{prog}: warning: %(message)s"))
    logging.basicConfig(handlers=[handler], level=logging.WARNING)
    logging.getLogger("trimesh").setLevel(logging.ERROR)  # its fallbacks log tracebacks as warnings
    # a write past RLIMIT_FSIZE (ulimit -f) fails with EFBIG, one line from files.write_atomic,
    # instead of the signal killing the process with its temporary file left
    if hasattr(signal, "SIGXFSZ") and threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _warn
            # NumPy's overflow/invalid notes say nothing a user can act on: what they lead to is
            # checked (a non-finite frame is refused, image.check_finite)
            warnings.simplefilter("ignore", RuntimeWarning)
            check_method_path()  # a bad POLARBUMP_METHOD_PATH: one line, before any work
            return body(list(sys.argv[1:] if argv is None else argv))
    except PolarbumpError as err:
        _say(prog, f"error: {err}")
        return 2
    except MemoryError:  # the last resort: outside every Stage (which names its own)
        _say(prog, f"error: {out_of_memory(None)}")
        return 2
    except KeyboardInterrupt:
        _say(prog, "interrupted")
        return 130
    except BrokenPipeError:
        _quiet_stdout()
        return 141


def _quiet_stdout() -> None:
    """stdout's reader has gone: point it at /dev/null so the interpreter's final flush does
    not raise again (the recipe of Python's signal documentation)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)
