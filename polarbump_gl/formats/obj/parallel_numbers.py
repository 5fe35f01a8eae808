"""Number parsing on every core, for the OBJ reader's big files.

NumPy's text parser (np.fromstring) holds the GIL: two threads parse no faster than one
(measured: 1.1-1.4x the serial time for the two halves of a 1M-triangle OBJ's `f` and `v`
sections). So the second half of the blocks goes to a forked worker process, the first half
is parsed here meanwhile, and the worker's arrays come back pickled (a copy of the result).
Small inputs stay serial: a fork and a pickle cost more than
they save below PARALLEL_BYTES, and so does everything while no core is idle.
"""

from __future__ import annotations

import os
from collections.abc import Callable

import numpy as np

from polarbump_gl.parallel_rows import workers

PARALLEL_BYTES = 8 << 20  # text below this is parsed in this process
# Only with a core to spare: on a machine whose other processes keep every core busy the worker
# only adds its fork and pickle (the whole 1M-triangle OBJ job measured 1.08x the serial
# reader's time that way, paired runs at load average 6 on 2 cores); the tests turn it off.
REQUIRE_IDLE_CORE = True


def _idle_core() -> bool:
    try:
        return os.getloadavg()[0] <= workers() - 1
    except OSError:  # no load average on this system
        return True


def _parse_all(parse: Callable, texts: list[bytes], dtype) -> list[np.ndarray]:
    return [parse(t, dtype) for t in texts]


def parse_blocks(parse: Callable[[bytes, type], np.ndarray], texts: list[bytes], dtype) -> list[np.ndarray]:
    """[parse(text, dtype) for text in texts], the later blocks in a worker process when the
    text is big and the machine has a second core. `parse` must be a module-level function
    (it is sent to the worker by name)."""
    total = sum(len(t) for t in texts)
    if len(texts) < 2 or total < PARALLEL_BYTES or workers() < 2 or (REQUIRE_IDLE_CORE and not _idle_core()):
        return _parse_all(parse, texts, dtype)
    import multiprocessing  # here: a small file's reader does not load it
    from concurrent.futures import ProcessPoolExecutor

    if "fork" not in multiprocessing.get_all_start_methods():
        return _parse_all(parse, texts, dtype)
    # split where half the bytes lie, so both processes have the same work
    cut = int(np.searchsorted(np.cumsum([len(t) for t in texts]), total / 2)) + 1
    cut = min(max(cut, 1), len(texts) - 1)
    # fork: the worker inherits the loaded modules (no import cost) and only ever parses
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
        later = pool.submit(_parse_all, parse, texts[cut:], dtype)
        first = _parse_all(parse, texts[:cut], dtype)
        return first + later.result()
