"""PngQueue: PNGs encoded and written on one background thread while the caller renders on.

Pillow's zlib encoder releases the GIL (two 800x600 encodes on two threads: 0.55x the time of
two in a row), so on a machine with a spare core a frame's PNG costs nothing while llvmpipe
compiles and draws the next one. Writes keep their order, at most `depth` wait (each holds one
frame's 8-bit pixels), and an error in a write (a full disk, a path that turned out a folder) is
raised in the caller's thread at the next put() or at the end of the `with` block, as the
one-line InputError files.write_atomic gives.
"""

from __future__ import annotations

from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np

from polarbump_gl.formats.output.frame import save_png


class PngQueue:
    def __init__(self, depth: int = 2) -> None:
        self._pool = ThreadPoolExecutor(1, thread_name_prefix="png")
        self._pending: deque[Future] = deque()
        self.depth = depth

    def put(self, path: Path, pixels: np.ndarray) -> None:
        """Write `pixels` to `path` (save_png) in the background; the caller must not change them."""
        while self._pending and (len(self._pending) >= self.depth or self._pending[0].done()):
            self._pending.popleft().result()  # re-raises a failed write here
        self._pending.append(self._pool.submit(save_png, path, pixels))

    def finish(self) -> None:
        """Every queued PNG written (or the first error raised)."""
        try:
            while self._pending:
                self._pending.popleft().result()
        finally:
            self._pool.shutdown(wait=True)

    def __enter__(self) -> PngQueue:
        return self

    def __exit__(self, kind, value, tb) -> None:
        if kind is None:
            self.finish()
        else:  # already failing: let the running write end (each is atomic), drop the rest
            for f in self._pending:
                f.cancel()
            self._pool.shutdown(wait=True)
