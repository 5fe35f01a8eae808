"""Every method variant compiled to AMD GPU code by Mesa's RADV/ACO, on a null device (no GPU needed).

    python render.py isa                                  # the five families, a table per stage
    python render.py isa --family navi21 --method tbn-world,polar-world
    python render.py isa --dump-isa polar-world --stage frag --family navi21
    python render.py isa --json docs/data/isa.json        # the figures the benchmark report reads
    python render.py isa --section-from out/bench/bench.json   # docs/benchmark.md's GPU-code section

Figures are ACO's static estimates for one wave (polarbump_gl/lab/isa/), not measured times.
Needs mesa-vulkan-drivers, libvulkan1 and glslang-tools (Debian; the `isa` extra has no Python part).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from polarbump_gl.errors import InputError, PolarbumpError
from polarbump_gl.formats.files import write_atomic
from polarbump_gl.lab.isa import glsl_vulkan, measure, spirv, table, vulkan
from polarbump_gl.lab.speed_error import isa_section
from polarbump_gl.methods.registry import parse_methods


class MissingTools(PolarbumpError):
    pass


DOC = Path("docs/benchmark.md")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--family",
        default=",".join(vulkan.FAMILIES),
        help=f"comma list of RADV_FORCE_FAMILY names (default {','.join(vulkan.FAMILIES)})",
    )
    p.add_argument("--method", default="all", help="a method, a comma list, or all (default); each with its variants")
    p.add_argument("--stage", choices=("frag", "vert"), help="only this stage's table (with --dump-isa: default frag)")
    p.add_argument("--dump-isa", metavar="VARIANT", help="print ACO's disassembly of one variant (first --family)")
    p.add_argument("--json", type=Path, metavar="PATH", help="also write the figures as JSON")
    p.add_argument(
        "--section-from",
        type=Path,
        metavar="BENCH_JSON",
        help="instead: rewrite --doc's GPU-code section from this bench.json and docs/data/isa.json (no compiling)",
    )
    p.add_argument("--doc", type=Path, default=DOC, help="the page --section-from rewrites (default %(default)s)")


def check_combination(args: argparse.Namespace) -> None:
    """Each mode reads its own options; one given to a mode that would ignore it is refused."""
    given = {
        "--family": args.family != ",".join(vulkan.FAMILIES),
        "--method": args.method != "all",
        "--stage": args.stage is not None,
        "--dump-isa": args.dump_isa is not None,
        "--json": args.json is not None,
    }
    if args.section_from is not None:
        extra = [name for name, on in given.items() if on]
        if extra:
            raise InputError(extra[0], "does not apply with --section-from (it compiles nothing)")
    elif args.doc != DOC:
        raise InputError("--doc", "only with --section-from")
    if args.dump_isa is not None:
        extra = [name for name in ("--method", "--json") if given[name]]
        if extra:
            raise InputError(extra[0], "does not apply with --dump-isa (it prints one variant)")


def families(spec: str) -> tuple[str, ...]:
    names = tuple(dict.fromkeys(s.strip() for s in spec.split(",") if s.strip()))
    bad = [n for n in names if n not in vulkan.FAMILIES]
    if bad or not names:
        raise InputError(
            "--family", f"unknown family {bad[0] if bad else spec!r}; choose from {', '.join(vulkan.FAMILIES)}"
        )
    return names


def variant(key: str) -> glsl_vulkan.Variant:
    found = {v.key: v for v in glsl_vulkan.variants()}
    if key not in found:
        raise InputError("--dump-isa", f"unknown variant {key!r}; choose from {', '.join(found)}")
    return found[key]


def run(args) -> int:
    check_combination(args)
    if args.section_from:
        plot_path = isa_section.splice_from_bench(args.section_from, args.doc)
        print(f"wrote {args.doc} ({isa_section.HEADING[3:]}) and {plot_path}")
        return 0
    fams = families(args.family)
    why = vulkan.missing() or spirv.missing()
    if why:
        raise MissingTools(f"cannot compile for AMD GPUs here: {why}")
    if args.dump_isa:
        print(measure.dump_isa(fams[0], variant(args.dump_isa), args.stage or "frag"))
        return 0
    methods = None if args.method == "all" else parse_methods(args.method)
    try:
        result = measure.measure(fams, glsl_vulkan.variants(methods))
    except (vulkan.VulkanError, spirv.CompileError) as err:
        raise MissingTools(str(err)) from None
    for stage in (args.stage,) if args.stage else ("frag", "vert"):
        print(table.text_table(result, stage) + "\n")
    print(
        "busy cyc/wave: ACO's inverse throughput, its static estimate of one wave's issue cycles; "
        "VGPRs/SGPRs: allocated (pre-sched: live before scheduling); waves/SIMD: occupancy"
    )
    if args.json:
        write_atomic(args.json, lambda tmp: tmp.write_text(json.dumps(result, indent=1) + "\n"))
        print(f"wrote {args.json}")
    return 0
