"""Work split in bands of rows over the machine's cores: threads, for NumPy passes that release
the GIL (ufuncs, take, astype on large arrays), so a 4096^2 map is decoded or halved on every
core without copying it to another process."""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

_POOL: ThreadPoolExecutor | None = None


def workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def for_bands(work: Callable[[int, int], None], rows: int, band: int) -> None:
    """work(start, stop) for consecutive bands of `band` rows covering 0 .. rows, in parallel
    when there are several bands and several cores; work writes its own slice of the output."""
    starts = range(0, rows, max(1, band))
    if len(starts) < 2 or workers() < 2:
        for s in starts:
            work(s, min(s + band, rows))
        return
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(workers(), thread_name_prefix="polarbump-bands")
    for f in [_POOL.submit(work, s, min(s + band, rows)) for s in starts]:
        f.result()  # re-raises a band's error here
