"""Number parsing on every core, for the OBJ reader's big files.

NumPy's text parser (np.fromstring) holds the GIL: two threads parse no faster than one
(measured: 1.1-1.4x the serial time for the two halves of a 1M-triangle OBJ's `f` and `v`
sections). So the second half of the blocks goes to a forked worker process, the first half
is parsed here meanwhile, and the worker's arrays come back pickled (a copy of the result,
about 1/20 of the parse time). Small inputs stay serial: a fork and a pickle cost more than
they save below PARALLEL_BYTES.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from polarbump_gl.bands import workers

PARALLEL_BYTES = 8 << 20  # text below this is parsed in this process


def _parse_all(parse: Callable, texts: list[bytes], dtype) -> list[np.ndarray]:
    return [parse(t, dtype) for t in texts]


def parse_blocks(parse: Callable[[bytes, type], np.ndarray], texts: list[bytes], dtype) -> list[np.ndarray]:
    """[parse(text, dtype) for text in texts], the later blocks in a worker process when the
    text is big and the machine has a second core. `parse` must be a module-level function
    (it is sent to the worker by name)."""
    total = sum(len(t) for t in texts)
    if len(texts) < 2 or total < PARALLEL_BYTES or workers() < 2:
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
