"""The bench result (bench.json) as the report code reads it, declared once (formats/schema.py).

`bench --from-json` and the committed GPU result (docs/data/bench_gpu.json) are checked against
RESULT before any table, summary or --docs page reads them, so a result missing a key that only
one of those reads (meta.wall_s, read by --docs alone) is refused in one line naming the key.
Every key that run.py writes and any reader reads is here; tests/test_bench.py holds that by
reading a real result through a recorder and checking each key path it saw is declared.
The "analysis" block is not declared: --from-json recomputes it (analysis.analyse).
"""

from __future__ import annotations

from polarbump_gl.errors import InputError
from polarbump_gl.formats.schema import ANY, BOOL, NULL, NUM, STR, Int, ListOf, MapOf, Maybe, Num, Obj, OneOf, validate

_COUNT = Int(0)
_MS = Num(0)
_STR_OR_NONE = Maybe(STR)

MACHINE = Obj(
    {
        "cpu": STR,
        "cores": Maybe(_COUNT),
        "threads": Maybe(_COUNT),
        "lp_num_threads": Maybe(ANY),  # the environment's text, shown as given
        "gl_renderer": STR,
        "gl_version": STR,
        "gl_vendor?": STR,
        "gl_core?": STR,
        "gl_software?": BOOL,
        "gl_backend?": STR,
        "egl_device?": _STR_OR_NONE,
        "python": STR,
        "numpy": STR,
        "moderngl": STR,
        "platform": STR,
    }
)
CONFIG = Obj(
    {
        "size": ListOf(Int(1), 2),
        "frames": Int(1),
        "warmup": _COUNT,
        "filter": STR,
        "quick": BOOL,
    }
)
META = Obj(
    {
        "machine": MACHINE,
        "config": CONFIG,
        "peer?": _STR_OR_NONE,
        "peer_unavailable?": _STR_OR_NONE,
        "wall_s": Num(0),  # read by --docs alone (report.py)
    }
)
OPS = Maybe(MapOf(Maybe(Num())))  # NIR op counts by kind (nir.KINDS); None when not counted
METHOD = Obj({"bytes_per_vertex": _COUNT, "ops": Maybe(Obj({"fragment": OPS, "vertex?": OPS}))})
TIME = Obj(
    {
        "median_ms": _MS,
        "min_ms": _MS,
        "max_ms": _MS,
        "frames": Int(1),
        "mpix_s": Num(0),
        "ratio_tbn": Num(0),
        "ratio_fetch": Maybe(Num(0)),
        "paired_ratio_tbn?": Num(0),
        "rounds_faster_than_tbn?": _COUNT,
    }
)
ERRORS = Obj({"max": NUM, "p99": NUM, "mean": NUM, "over1_pct": NUM, "angle_max": NUM})
RESULT_ROW = Obj({"time": TIME, "method": ERRORS, "impl": Maybe(ERRORS), "verified": BOOL, "note?": STR})
PEER = Obj(
    {
        "median_ms": _MS,
        "min_ms": _MS,
        "max_ms": _MS,
        "frames?": Int(1),
        "mpix_s": Num(0),
        "render_call_ms?": Maybe(_MS),
    }
)
SCENE = Obj(
    {
        "triangles": _COUNT,
        "vertices": _COUNT,
        "covered_pixels": _COUNT,
        "results": MapOf(RESULT_ROW),
        "peer?": Maybe(PEER),
    }
)
GPU_ROW = Obj(
    {
        "gpu_median_ms": _MS,
        "gpu_min_ms": _MS,
        "gpu_max_ms": _MS,
        "wall_median_ms": _MS,
        "mpix_s": Num(0),
        "ratio_tbn": Num(0),
        "paired_ratio_tbn": Num(0),
        "rounds_faster_than_tbn": _COUNT,
        "frames": Int(1),
        "cpu_bound": BOOL,
    }
)
GPU_SCENE = Obj({"covered_pixels": _COUNT, "reps": Int(1), "results": MapOf(GPU_ROW)})
GPU = Obj(
    {
        "unavailable?": _STR_OR_NONE,
        "runs?": MapOf(MapOf(GPU_SCENE)),  # size key -> scene -> figures
        "skipped?": ListOf(STR),
        "frames?": Int(1),
        "warmup?": _COUNT,
        "target_ms?": Num(0),
        "filter?": STR,
    }
)
COSTS = Maybe(MapOf(Num()))  # ns per pixel by op (opcost.py)
RESULT = Obj(
    {
        "meta": META,
        "methods": MapOf(METHOD),
        "scenes": MapOf(SCENE, least=1),  # every table and conclusion reads a first scene
        "opcost?": COSTS,
        "opcost_latency?": COSTS,
        "gpu?": Maybe(GPU),
    }
)


# The committed GPU result (docs/data/bench_gpu.json) as gpu_tables.section reads it: its own
# timer-query figures, the machine line's keys (all optional there) and the errors beside them.
GPU_RESULT = Obj(
    {
        "meta": Obj(
            {
                "machine": Obj(
                    {
                        k: OneOf(STR, NUM, BOOL, NULL)
                        for k in (*(f"{k}?" for k in MACHINE.required), *(f"{k}?" for k in MACHINE.optional))
                    }
                ),
                "config": Obj({"size": ListOf(Int(1), 2)}),
            }
        ),
        "scenes": MapOf(Obj({"results": MapOf(Obj({"method": Obj({"p99": NUM}), "time": Obj({"median_ms": _MS})}))})),
        "gpu": GPU,
    }
)


def check_result(doc, source) -> dict:
    """The bench result `doc` read from `source`, or an InputError naming the first bad key."""
    validate(doc, RESULT, source)
    for sname, s in doc["scenes"].items():
        for n in ("tbn", *s["results"]):  # every ratio is to tbn; every row has its method's record
            if n not in s["results"]:
                raise InputError(source, f"scenes.{sname}.results.{n}: missing")
            if n not in doc["methods"]:
                raise InputError(source, f"methods.{n}: missing (scene {sname} has results for it)")
    return doc
