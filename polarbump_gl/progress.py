"""Progress of long work on stderr: a one-line bar on a terminal, a line per tenth elsewhere
(a log file, CI), so long runs show they are alive without flooding a log."""

from __future__ import annotations

import sys
import time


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
