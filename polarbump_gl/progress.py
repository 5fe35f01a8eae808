"""Progress of long work on stderr: a one-line bar on a terminal, a line per tenth elsewhere
(a log file, CI), so long runs show they are alive without flooding a log."""

from __future__ import annotations

import sys
import threading
import time

from polarbump_gl import budget


class Progress:
    def __init__(self, total: int, unit: str = "", stream=None, width: int = 28):
        self.total, self.unit, self.done, self.width = max(total, 1), unit, 0, width
        self.stream = stream or sys.stderr
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.start = time.perf_counter()
        self._tenth = -1

    def update(self, n: int = 1, label: str = "") -> None:
        self.done = min(self.done + n, self.total)
        frac = self.done / self.total
        elapsed = time.perf_counter() - self.start
        count = f"{self.done}/{self.total} {self.unit}".rstrip() if self.unit else ""
        text = " ".join(t for t in (count, label) if t)
        if self.tty:
            bar = "#" * int(frac * self.width)
            self.stream.write(f"\r[{bar:<{self.width}}] {frac * 100:3.0f}% {elapsed:5.0f}s {text[:70]:<70}")
            if self.done >= self.total:
                self.stream.write("\n")
        elif int(frac * 10) > self._tenth:
            self._tenth = int(frac * 10)
            self.stream.write(f"[{self._tenth * 10:3d}%] {elapsed:5.0f}s {text}\n")
        self.stream.flush()

    def close(self) -> None:
        """End the terminal line if the work stopped short of its total."""
        if self.tty and self.done < self.total:
            self.stream.write("\n")
            self.stream.flush()


class Stage:
    """`with Stage("reading m.obj"):` around work of unknown length. On a terminal, once the work
    has run for `after` seconds, a line shows what is running and for how long (refreshed every
    half second) and ends with the total; quick work and non-terminal streams print nothing.
    A MemoryError inside becomes budget.out_of_memory(label): one line naming this stage."""

    def __init__(self, label: str, stream=None, after: float = 1.0, show: bool = True):
        self.label, self.after = label, after
        self.stream = stream or sys.stderr
        # show=False: only the MemoryError's name (a frame's stages: no ticker thread per frame)
        self.tty = show and getattr(self.stream, "isatty", lambda: False)()
        self._shown = False

    def __enter__(self):
        self.start = time.perf_counter()
        if self.tty:
            self._stop = threading.Event()
            self._thread = threading.Thread(target=self._tick, daemon=True)
            self._thread.start()
        return self

    def _tick(self) -> None:
        if self._stop.wait(self.after):
            return
        while True:
            self._shown = True
            self.stream.write(f"\r{self.label} ... {time.perf_counter() - self.start:5.1f}s")
            self.stream.flush()
            if self._stop.wait(0.5):
                return

    def __exit__(self, kind, value, tb) -> None:
        if self.tty:
            self._stop.set()
            self._thread.join()
            if self._shown:
                self.stream.write(f"\r{self.label} ... {time.perf_counter() - self.start:5.1f}s, done\n")
                self.stream.flush()
        if kind is not None and issubclass(kind, MemoryError):
            raise budget.out_of_memory(self.label) from None
