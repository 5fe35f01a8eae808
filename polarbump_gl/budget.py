"""The memory budget: every stage that allocates in proportion to a map or a mesh (image decode,
height-to-normal, a texture upload with its mipmaps, per-corner tangents) estimates its own
peak before it allocates, and refuses in one line when the estimate passes the budget, instead
of ending in MemoryError, an OOM kill or hours of swapping.

The budget is POLARBUMP_MEMORY_BUDGET when set: bytes with an optional K/M/G/T suffix (powers of
1024: `512M`, `4G`), or a fraction of the machine's memory (`0.25`). Otherwise DEFAULT_FRACTION
of the machine's memory: its physical memory, or the cgroup's limit when that is lower (a
container). A stage's estimate counts what it allocates, not what the process already holds,
so half the machine leaves the other half for those (the mesh, the GL context and, on llvmpipe,
its textures in host memory) and for the rest of the system. The estimates are upper bounds of
the measured peaks (tests/test_memory_budget.py measures them with tracemalloc).
"""

from __future__ import annotations

import os
import re

from polarbump_gl.errors import InputError

ENV = "POLARBUMP_MEMORY_BUDGET"
DEFAULT_FRACTION = 0.5
_UNITS = {"": 1, "K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}
_CGROUP_FILES = ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes")


def machine_bytes() -> int:
    """Physical memory, or the cgroup's memory limit when that is lower."""
    total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    for path in _CGROUP_FILES:
        try:
            with open(path) as f:
                text = f.read().strip()
        except OSError:
            continue
        if text.isdigit() and 0 < int(text) < total:
            total = int(text)
    return total


def budget_bytes() -> int:
    text = os.environ.get(ENV, "").strip()
    if not text:
        return int(DEFAULT_FRACTION * machine_bytes())
    m = re.fullmatch(r"(\d+(?:\.\d*)?|\.\d+)\s*([KMGT]?)(?:i?B)?", text, re.I)
    if m is None:
        raise InputError(ENV, f"expected bytes (e.g. 512M, 4G) or a fraction of memory (e.g. 0.25), got {text!r}")
    value, unit = float(m.group(1)), m.group(2).upper()
    if not unit and value <= 1.0 and "." in m.group(1):
        return int(value * machine_bytes())
    if value < 1:
        raise InputError(ENV, f"the budget must be at least 1 byte, got {text!r}")
    return int(value * _UNITS[unit])


def describe(n: float) -> str:
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= size:
            return f"{n / size:.1f} {unit}"
    return f"{int(n)} bytes"


def check(stage: str, estimate: float, source) -> None:
    """Refuse `stage` (e.g. "decoding a 16000x3000 16-bit RGB image") before it allocates
    `estimate` bytes, when that passes the budget."""
    budget = budget_bytes()
    if estimate > budget:
        given = os.environ.get(ENV, "").strip()
        how = f"{ENV}={given}" if given else f"{DEFAULT_FRACTION:.0%} of this machine's memory"
        raise InputError(
            source,
            f"{stage} needs about {describe(estimate)}, over the memory budget of {describe(budget)} ({how}); "
            f"set {ENV} (e.g. 8G) to change it",
        )
