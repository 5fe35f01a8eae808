"""The contract every fuzz case is held to, and a counting runner for long fuzz runs.

A case is a set of files (bytes, or the marks FIFO and DIR) written into a fresh folder, and
the argv of one command run in-process from that folder. `violations(case)` runs it and lists
every way it broke the contract of the bad-input rule:
- the command returns 0 (done), 1 (a batch with failed items, each reported; `check` with a
  finding at warning or above) or 2; with 2 the
  non-warning part of stderr is exactly one line starting with the program's name;
- no exception escapes, nothing says Traceback, no run takes 30 s or more (64x48 frames);
- every frame rendered by a run that succeeded has finite covered pixels;
- no temporary file is left and no input file is changed (case["inputs"], default every file;
  a file the case does not read may be replaced by an output named after it).

    python -m tests.fuzz 10000              # the long run: counts, signatures, time
    python -m tests.fuzz 2000 gltf          # one kind of input only (a key of strategies.ALL, or large)
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import re
import resource
import signal
import sys
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path

import numpy as np

FIFO, DIR = "<fifo>", "<dir>"
HANG_SECONDS = float(os.environ.get("POLARBUMP_FUZZ_HANG_S", "30"))  # the contract: 30 s at 64x48
TEMP_MARKS = (".pb-", ".tmp")
PROGRESS = re.compile(r"\[\s*\d+%\] ")  # progress.py's line per tenth (not a terminal): not an error line
RAW_REASON = re.compile(r"failed: item \d+ \(.*?\): [A-Z]\w*(Error|Exception): ")  # a bare exception


class Hang(Exception):
    pass


def _on_alarm(signum, frame):
    raise Hang(f"still running after {HANG_SECONDS:g} s")


def materialise(root: Path, files: dict) -> None:
    for rel, content in files.items():
        path = root / os.fsdecode(rel) if isinstance(rel, bytes) else root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if content == FIFO:
            os.mkfifo(path)
        elif content == DIR:
            path.mkdir(exist_ok=True)
        else:
            path.write_bytes(content)


def snapshot(root: Path) -> dict[str, str]:
    """Relative path -> content hash of every regular file (pipes are never opened)."""
    out = {}
    for dirpath, _, names in os.walk(root):
        for n in names:
            p = os.path.join(dirpath, n)
            st = os.lstat(p)
            if not os.path.islink(p) and (st.st_mode & 0o170000) == 0o100000:
                with open(p, "rb") as f:
                    out[os.path.relpath(p, root)] = hashlib.sha1(f.read()).hexdigest()
    return out


class _Frames:
    """Records every frame Renderer.render returns, and shares one Renderer per backend so ten
    thousand runs do not make ten thousand GL contexts. A context is never freed by the garbage
    collector (moderngl needs ctx.release()), so each one a command made for itself stayed: 1-2 MB
    of llvmpipe state a case, the runner's RSS growth to several GB on a long run. Every command's
    create_context is therefore replaced by a token naming the backend (make() turns it into the
    shared Renderer), and every Renderer() a command makes is the shared one."""

    def __init__(self):
        import importlib

        from polarbump_gl.gl.renderer import Renderer

        self.Renderer = Renderer
        self.frames: list = []
        self.cache: dict = {}
        original = Renderer.render

        def render(r, *a, **k):
            f = original(r, *a, **k)
            self.frames.append(f)
            return f

        self.patches = [(Renderer, "render", render)]
        for name in ("scene_args", "batch.engine_local", "batch.throughput", "validate", "bench", "hard_cases"):
            module = importlib.import_module(f"polarbump_gl.cli.{name}")
            self.patches.append((module, "Renderer", self.make))
            if hasattr(module, "create_context"):
                self.patches.append((module, "create_context", context_token))

    @contextlib.contextmanager
    def applied(self):
        """The patches, for one case only: the tests that run after the fuzz in the same process
        see the commands as they are."""
        saved = [(obj, name, getattr(obj, name)) for obj, name, _ in self.patches]
        for obj, name, value in self.patches:
            setattr(obj, name, value)
        try:
            yield
        finally:
            for obj, name, value in saved:
                setattr(obj, name, value)

    def make(self, ctx=None, backend="auto"):
        key = ctx if isinstance(ctx, tuple) else (backend, None)  # a token from context_token()
        if key not in self.cache:
            from polarbump_gl.gl.context import create_context

            self.cache[key] = self.Renderer(create_context(*key))  # a bad backend or device: its one line
        return self.cache[key]


def context_token(backend="auto", device=None) -> tuple:
    """Stands in for gl.context.create_context in the commands: what make() is to share (it makes
    the context, once per backend and EGL device, and so raises create_context's own errors)."""
    return (backend, device)


_STATE: dict = {}


def _install():
    if "frames" not in _STATE:
        _STATE["frames"] = _Frames()
    return _STATE["frames"]


def run_case(case: dict, root: Path) -> tuple[int | None, str, str, BaseException | None]:
    from polarbump_gl.cli.main import main as cli_main

    prefix = ["heightmap"] if case.get("program") == "heightmap" else []  # the others name their command
    out, err = io.StringIO(), io.StringIO()
    old_cwd = os.getcwd()
    old = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS)
    code, exc = None, None
    saved_env = {k: os.environ.get(k) for k in case.get("env", {})}  # e.g. POLARBUMP_MEMORY_BUDGET
    fsize = resource.getrlimit(resource.RLIMIT_FSIZE)
    old_xfsz = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit: EFBIG, not death
    try:
        os.environ.update(case.get("env", {}))
        os.chdir(root)
        if case.get("fsize") is not None:  # the soft limit only, so it can be lifted again below
            resource.setrlimit(resource.RLIMIT_FSIZE, (case["fsize"], fsize[1]))
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), _install().applied():
            try:
                code = cli_main(prefix + list(case["argv"]))
            except SystemExit as e:  # argparse's --help and usage errors
                code = e.code if isinstance(e.code, int) else 2
    except BaseException as e:  # noqa: B036 - an escaping exception is what the fuzz looks for
        exc = e
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, fsize)
        signal.signal(signal.SIGXFSZ, old_xfsz)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
        os.chdir(old_cwd)
        for k, v in saved_env.items():
            os.environ.pop(k, None) if v is None else os.environ.__setitem__(k, v)
    return code, out.getvalue(), err.getvalue(), exc


def violations(case: dict) -> list[str]:
    """Every way the case breaks the contract, as short signatures ([] when it keeps it)."""
    frames = _install()
    with tempfile.TemporaryDirectory(prefix="pbfuzz-") as tmp:
        root = Path(tmp)
        materialise(root, case["files"])
        before = snapshot(root)
        frames.frames.clear()
        start = time.perf_counter()
        code, out, err, exc = run_case(case, root)
        _STATE.setdefault("codes", Counter())[code] += 1
        _STATE["last"] = (code, out, err if exc is None else err + "".join(traceback.format_exception(exc)[-6:]))
        seconds = time.perf_counter() - start
        after = snapshot(root)
        mine = tuple(Path(o).stem for o in case.get("outputs", ()) if Path(o).stem)  # outputs asked for
        left = [
            p
            for p in after
            if p not in before
            and any(m in os.path.basename(p) for m in TEMP_MARKS)
            and not os.path.basename(p).startswith(mine)
        ]
    bad = []
    if isinstance(exc, Hang) or seconds >= HANG_SECONDS:
        bad.append(f"hang: over {HANG_SECONDS:g} s")
    elif exc is not None:
        bad.append(f"exception: {type(exc).__name__}: {str(exc)[:80]}")
    if "Traceback" in err or "Traceback" in out:
        bad.append("traceback printed")
    if exc is None and code not in (0, 1, 2):
        bad.append(f"exit code {code}")
    if code == 1 and case.get("program") not in ("batch", "check"):  # check: a finding, as a linter's
        bad.append("exit code 1 outside batch and check")
    if code == 2:
        lines = [ln for ln in err.strip().splitlines() if ": warning: " not in ln and not PROGRESS.match(ln)]
        if len(lines) != 1:
            bad.append(f"{len(lines)} error lines")
        elif ": error: " not in lines[0] or not lines[0].split(": error: ", 1)[1].strip():
            bad.append("error line without a problem")
    if code == 1:
        for ln in err.splitlines():
            if "failed:" in ln and ("[Errno" in ln or RAW_REASON.search(ln)):
                bad.append("raw exception text in a batch report")
                break
    if code in (0, 1):
        # a batch reports the items whose frames it refused as NaN/Inf (one line an item, whatever
        # its frame count) among its failures: those frames were not written
        refused = 1 << 30 if code == 1 and "came out NaN or Inf" in err else 0
        non_finite = sum(not np.isfinite(np.asarray(f.color)[np.asarray(f.mask)]).all() for f in frames.frames)
        if non_finite > refused:
            bad.append("non-finite frame written")
    if left:
        bad.append("temporary file left")
    inputs = case.get("inputs")  # the files the run reads; None: every file of the case
    changed = [p for p in before if after.get(p) != before[p] and (inputs is None or p in inputs)]
    if changed:
        bad.append("input changed or removed")
    return bad


def _run_kind(name, strategy, examples, counts, found, first) -> None:
    import hypothesis
    from hypothesis import HealthCheck, given, settings

    @settings(
        max_examples=examples,
        deadline=None,
        database=None,
        suppress_health_check=list(HealthCheck),
        phases=[hypothesis.Phase.generate],  # count every failure, do not stop and shrink
    )
    @given(strategy)
    def run(case):
        counts[name] += 1
        for sig in violations(case):
            found[(name, sig)] += 1
            first.setdefault((name, sig), (case, _STATE["last"]))

    t = time.perf_counter()
    _STATE["codes"] = Counter()
    run()
    codes = ", ".join(f"exit {k}: {v}" for k, v in sorted(_STATE["codes"].items(), key=str))
    rss = f"rss {rss_mb():.0f} MB (peak {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f})"
    print(f"{name:<10} {counts[name]:6d} cases {time.perf_counter() - t:8.1f} s   {rss}   ({codes})", flush=True)


def rss_mb() -> float:
    """This process's resident memory now, MB (Linux /proc)."""
    with open("/proc/self/status") as f:
        return next(int(ln.split()[1]) / 1024 for ln in f if ln.startswith("VmRSS:"))


def main(argv=None) -> int:
    """The long run: every strategy, N cases in all, failures counted by signature."""
    from tests.fuzz import strategies

    total = int((argv or sys.argv[1:] or ["10000"])[0])
    only = (argv or sys.argv[1:] or [None, None])[1:2]
    kinds = {k: v for k, v in strategies.ALL.items() if not only or only[0] in (None, k)}
    per = max(1, total // max(1, len(kinds)))
    found: Counter = Counter()
    first: dict = {}
    counts: Counter = Counter()
    start = time.perf_counter()
    for name, strategy in kinds.items():
        _run_kind(name, strategy, per, counts, found, first)
    if not only or only[0] == "large":
        for name, strategy in strategies.LARGE.items():
            _run_kind(name, strategy, 12, counts, found, first)
    seconds = time.perf_counter() - start
    print(
        f"{sum(counts.values())} cases in {seconds:.0f} s; {sum(found.values())} failing cases, {len(found)} signatures"
    )
    for (name, sig), n in found.most_common():
        ex, (code, _, err) = first[(name, sig)]
        print(f"  {n:5d}  {name}: {sig}   e.g. argv={[a[:60] for a in ex['argv']]}", flush=True)
        print("         exit", code, "stderr:", err.strip().replace("\n", "\n         ")[:600], flush=True)
    return 1 if found else 0


if __name__ == "__main__":
    raise SystemExit(main())
