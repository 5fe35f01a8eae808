"""Speed against error: every method variant, timed and checked against the float64 reference.

    python render.py bench              # full run: 1920x1080, four scenes, into out/bench/
    python render.py bench --quick      # 320x240, two scenes, in well under a minute
    python render.py bench --docs       # full run, and docs/benchmark.md + docs/img/bench_*
    python render.py bench --gpu-report # a GPU machine's run (.ci/gpu-report.sh, lab/speed_error/gpu_report.py)

Per scene and variant (every method in the registry, so new ones are measured too):
- errors against the float64 reference, first: implementation (GL X vs reference X) and
  method (GL X vs reference tbn): max, p99 and mean in 8-bit levels (linear x 255), and the max angle
  of L'' in degrees. A variant whose implementation p99 is over 1 level is flagged;
- frame time: median over --frames frames after warm-up, wall clock around draw + finish,
  the variants interleaved round-robin (and pyrender's frame with them when installed);
- on a hardware GL, GPU frame time from GL timer queries at --gpu-sizes (lab/timing.py); on
  llvmpipe these are not reported (its queries do not see the shading);
- op counts from Mesa's NIR (nir.py), bytes per vertex, and per-op costs (opcost.py), from
  which the slowest variant's cost is broken down.
Writes bench.json, bench.csv, bench.md and (with matplotlib, the `plot` extra) bench.png.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from polarbump_gl.cli.options import size
from polarbump_gl.cli.outputs import output_folder
from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import parse_json, read_input
from polarbump_gl.gl.context import create_context
from polarbump_gl.gl.renderer import Renderer
from polarbump_gl.lab.speed_error import gpu_report, report
from polarbump_gl.lab.speed_error.result_schema import check_result
from polarbump_gl.lab.speed_error.run import (
    FULL_SCENES,
    Config,
    analyse,
    bench_scene,
    check_finite,
    quick_config,
    run_bench,
    to_json,
)
from polarbump_gl.lab.speed_error.tables import markdown_tables, write_outputs
from polarbump_gl.methods.registry import parse_methods


# -- the report --------------------------------------------------------------------------
def write_report(result: dict, doc: Path, img_dir: Path, out_dir: Path | None = None) -> list[Path]:
    return report.write(result, doc, img_dir, out_dir)


# -- command line ------------------------------------------------------------------------
def sizes(text: str) -> tuple[tuple[int, int], ...]:
    return tuple(size(part) for part in text.split(",") if part.strip())


def add_gpu_report_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--gpu-report",
        action="store_true",
        help="the GPU machine's run: every method, timer queries at --gpu-sizes, no NIR counts, "
        "probes or peer; writes the report pages under --out (see polarbump_gl/lab/speed_error/gpu_report.py)",
    )
    p.add_argument(
        "--gpu-sizes",
        type=sizes,
        metavar="WxH,...",
        help="timer-query frame sizes (default 1920x1080,3840x2160; quick 320x240); not reported on llvmpipe",
    )
    p.add_argument(
        "--budget-s",
        type=float,
        help=f"--gpu-report only: timer-query scenes not started this many seconds after the start are skipped "
        f"(default {gpu_report.BUDGET_S:g})",
    )


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--quick",
        action="store_true",
        help="320x240, scenes default and sphere-pole, 5 frames, no peer: the test suite's mode (well under a minute)",
    )
    p.add_argument("--size", type=size, metavar="WxH", help="frame size (default 1920x1080; quick 320x240)")
    p.add_argument("--frames", type=int, help="timed frames per variant after warm-up (default 15; quick 5)")
    p.add_argument("--scenes", help=f"comma list (default {','.join(FULL_SCENES)})")
    p.add_argument("--method", default="all", help="a method, a comma list, or all (default); tbn is always added")
    p.add_argument(
        "--filter",
        choices=("trilinear", "bilinear", "nearest"),
        default="trilinear",
        help="normal-map filtering while timing (errors always use bilinear, which the reference emulates)",
    )
    p.add_argument("--out", type=Path, default=Path("out/bench"), help="output folder (default out/bench)")
    p.add_argument("--docs", action="store_true", help="also write docs/benchmark.md and docs/img/bench_*.png")
    peer = p.add_mutually_exclusive_group()
    peer.add_argument("--peer", action="store_true", help="time pyrender beside ours (default in a full run)")
    peer.add_argument("--no-peer", action="store_true", help="skip pyrender")
    p.add_argument("--no-ops", action="store_true", help="skip the NIR op counts")
    p.add_argument("--no-opcost", action="store_true", help="skip the per-op cost probes")
    p.add_argument("--backend", choices=("auto", "egl", "osmesa"), default="auto")
    p.add_argument(
        "--egl-device",
        type=int,
        metavar="N",
        help="EGL device index (default: $POLARBUMP_EGL_DEVICE, else the first hardware device)",
    )
    add_gpu_report_arguments(p)
    p.add_argument(
        "--from-json",
        type=Path,
        metavar="BENCH.json",
        help="no new run: rewrite the tables, plot "
        "and (with --docs) the report from a saved bench.json (and the bench_peer.png beside it)",
    )


def config_from_args(args) -> Config:
    cfg = quick_config() if args.quick else Config()
    if args.size:
        cfg.size = args.size
    if args.frames is not None:
        if args.frames < 1:
            raise InputError("--frames", "must be at least 1")
        cfg.frames = args.frames
    if args.scenes:
        cfg.scenes = tuple(s.strip() for s in args.scenes.split(",") if s.strip())
        if not cfg.scenes:
            raise InputError("--scenes", f"no scene named in {args.scenes!r}; choose from {', '.join(FULL_SCENES)}")
        for s in cfg.scenes:
            if s != "dense":
                bench_scene(s)  # raises InputError on a bad name
    if args.method != "all":
        cfg.methods = tuple(m.name for m in parse_methods(args.method))
    cfg.filter = args.filter
    if getattr(args, "gpu_sizes", None):
        cfg.gpu_sizes = args.gpu_sizes
    peer, no_peer = args.peer, args.no_peer
    cfg.peer = (cfg.peer or peer) and not no_peer
    cfg.ops = not args.no_ops
    cfg.opcost = not args.no_opcost
    return cfg


def run(args) -> int:
    if args.budget_s is not None and not args.gpu_report:
        raise InputError("--budget-s", "applies only with --gpu-report (the timer-query run)")
    if args.budget_s is None:
        args.budget_s = gpu_report.BUDGET_S
    for folder in (args.out, *([Path("docs"), Path("docs/img")] if args.docs else [])):
        output_folder(folder, create=False)  # checked before the run, not after minutes of it
    if args.gpu_report:
        return gpu_report.run(config_from_args(args), args)
    if args.from_json:
        # read as an input, so no output of this run may replace it (--out its own folder)
        result = parse_json(read_input(args.from_json, "bench result"), args.from_json, "bench result")
        check_result(result, args.from_json)  # every key any table, summary or --docs reads
        try:  # derived figures follow the current analysis code; the tables are made once to check the file
            result["analysis"] = analyse(result)
            markdown_tables(result), summary(result)
        except (KeyError, TypeError, IndexError, ValueError, AttributeError) as err:
            raise InputError(
                args.from_json, f"not a bench result of this version ({type(err).__name__}: {err})"
            ) from None
        pictures = args.from_json.parent  # where the run left bench_peer.png
    else:
        result = run_bench(config_from_args(args), Renderer(create_context(args.backend, args.egl_device)))
        pictures = args.out
    paths = write_outputs(result, args.out)
    for _kind, p in paths.items():
        if p is not None:
            print(f"wrote {p}")
    if paths["png"] is None:
        print('no plot: matplotlib is not installed; pip install -e ".[plot]" and rerun for bench.png')
    if args.docs:
        for p in write_report(result, Path("docs/benchmark.md"), Path("docs/img"), pictures):
            print(f"wrote {p}")
    print(summary(result))
    bad = check_finite(to_json(result))
    if bad:
        print(f"warning: non-finite figures at {', '.join(bad[:5])}", file=sys.stderr)
    return 0


def summary(result: dict) -> str:
    lines = []
    for sname, s in result["scenes"].items():
        res = s["results"]
        fast = sorted(res, key=lambda n: res[n]["time"]["median_ms"])
        peer = f", pyrender {s['peer']['median_ms']:.2f} ms" if s.get("peer") else ""
        lines.append(
            f"{sname}: tbn {res['tbn']['time']['median_ms']:.2f} ms{peer}; fastest {fast[0]} "
            f"{res[fast[0]]['time']['median_ms']:.2f} ms; slowest {fast[-1]} "
            f"{res[fast[-1]]['time']['median_ms']:.2f} ms"
        )
        unverified = [n for n, r in res.items() if not r["verified"]]
        if unverified:
            lines.append(f"  implementation p99 over 1 level or no mirror: {', '.join(unverified)}")
    return "\n".join(lines)
