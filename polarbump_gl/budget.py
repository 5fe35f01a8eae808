"""The memory budget: every stage that allocates in proportion to a map or a mesh (image decode,
height-to-normal, a texture upload with its mipmaps, per-corner tangents) estimates its own
peak before it allocates, and refuses in one line when the estimate passes the budget, instead
of ending in MemoryError, an OOM kill or hours of swapping.

The budget is POLARBUMP_MEMORY_BUDGET when set: bytes with an optional K/M/G/T suffix (powers of
1024: `512M`, `4G`), or a fraction of the memory this process can use (`0.25`). Otherwise
DEFAULT_FRACTION of that memory: the smallest of physical memory, the cgroup's limit (a
container), what RLIMIT_AS leaves (`ulimit -v`, a limit on the whole address space: less the
VmSize already mapped) and what RLIMIT_DATA leaves (`ulimit -d`: less VmData). A stage's estimate counts what it allocates, not what the process already holds,
so half the machine leaves the other half for those (the mesh, the GL context and, on llvmpipe,
its textures in host memory) and for the rest of the system. The estimates are upper bounds of
the measured peaks (tests/test_memory_budget.py measures them with tracemalloc).
"""

from __future__ import annotations

import os
import re
import resource

from polarbump_gl.errors import InputError, OutOfMemory

ENV = "POLARBUMP_MEMORY_BUDGET"
DEFAULT_FRACTION = 0.5
_UNITS = {"": 1, "K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}
_CGROUP_FILES = ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes")


def _cgroup_bytes() -> int | None:
    for path in _CGROUP_FILES:
        try:
            with open(path) as f:
                text = f.read().strip()
        except OSError:
            continue
        if text.isdigit() and int(text) > 0:
            return int(text)
    return None


def _status_bytes(key: str) -> int:
    """A VmSize/VmData line of /proc/self/status in bytes (0 where there is no /proc)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return 0


def _rlimit_left(limit: int, in_use: str) -> int | None:
    soft = resource.getrlimit(limit)[0]
    if soft == resource.RLIM_INFINITY:
        return None
    return max(0, soft - _status_bytes(in_use))


def memory_limits() -> list[tuple[int, str]]:
    """(bytes, what) of every limit on the memory this process can still take, smallest first."""
    out = [(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"), "this machine's memory")]
    for value, what in (
        (_cgroup_bytes(), "the container's memory limit"),
        (_rlimit_left(resource.RLIMIT_AS, "VmSize"), "the address space RLIMIT_AS (ulimit -v) leaves"),
        (_rlimit_left(resource.RLIMIT_DATA, "VmData"), "the data RLIMIT_DATA (ulimit -d) leaves"),
    ):
        if value is not None:
            out.append((value, what))
    return sorted(out, key=lambda pair: pair[0])


def machine_bytes() -> int:
    """The memory this process can use: the smallest of memory_limits()."""
    return memory_limits()[0][0]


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
        how = f"{ENV}={given}" if given else f"{DEFAULT_FRACTION:.0%} of {memory_limits()[0][1]}"
        raise InputError(
            source,
            f"{stage} needs about {describe(estimate)}, over the memory budget of {describe(budget)} ({how}); "
            f"set {ENV} (e.g. 8G) to change it",
        )


def out_of_memory(stage: str | None) -> OutOfMemory:
    """The last resort: a MemoryError the estimates did not foresee, as one line naming the stage
    and the knobs (the size of what it worked on, or the budget that refuses it beforehand)."""
    where = f" while {stage}" if stage else ""
    left, what = memory_limits()[0]
    return OutOfMemory(
        f"out of memory{where} ({describe(left)} left: {what}); use a smaller --size or map, "
        f"or set {ENV} lower (e.g. 1G) so that the stage is refused before it allocates"
    )
