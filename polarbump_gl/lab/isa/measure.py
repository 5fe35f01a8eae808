"""Every variant compiled for every family: ACO's statistics per stage, as a JSON-ready dict.

SPIR-V is made once per variant (it does not depend on the family; glslangValidator runs in a
thread pool, as its start-up dominates), then one null device per family compiles each pipeline.
"""

from __future__ import annotations

import subprocess
from concurrent.futures import ThreadPoolExecutor

from polarbump_gl.lab.isa import glsl_vulkan, spirv
from polarbump_gl.lab.isa import vk_structs as V
from polarbump_gl.lab.isa.vulkan import FAMILIES, NullDevice, Stage, VertexInput

STAGES = {"vert": V.STAGE_VERTEX, "frag": V.STAGE_FRAGMENT}
# ACO's statistic names (radv_pipeline.c, aco_statistic_infos) -> the JSON's
FIELDS = {
    "Instructions": "instructions",
    "Inverse Throughput": "busy_cycles",
    "Latency": "latency",
    "VGPRs": "vgprs",
    "SGPRs": "sgprs",
    "Pre-Sched VGPRs": "presched_vgprs",
    "Pre-Sched SGPRs": "presched_sgprs",
    "Code size": "code_size",
    "Spilled VGPRs": "spilled_vgprs",
    "Spilled SGPRs": "spilled_sgprs",
    "Subgroups per SIMD": "occupancy",
    "Copies": "copies",
    "Branches": "branches",
}


class Compiled:
    """One variant's SPIR-V for both stages, its vertex input, and its colour target count."""

    def __init__(self, variant: glsl_vulkan.Variant):
        vert, frag, (attrs, stride) = glsl_vulkan.sources(variant)
        self.variant = variant
        self.vertex = VertexInput(attrs, stride)
        self.words = {
            "vert": spirv.compile_glsl(vert, V.STAGE_VERTEX, variant.key),
            "frag": spirv.compile_glsl(frag, V.STAGE_FRAGMENT, variant.key),
        }
        self.reflection = {k: spirv.reflect(w) for k, w in self.words.items()}
        self.color_targets = len(self.reflection["frag"]["outputs"])

    def stages(self) -> list[Stage]:
        return [Stage(STAGES[k], w, self.reflection[k]["bindings"]) for k, w in self.words.items()]


def compile_all(variants: list[glsl_vulkan.Variant], workers: int = 4) -> list[Compiled]:
    with ThreadPoolExecutor(workers) as pool:
        return list(pool.map(Compiled, variants))


def figures(stats: dict, subgroup_size: int) -> dict:
    out = {FIELDS[k]: int(v) for k, v in stats.items() if k in FIELDS}
    out["subgroup_size"] = subgroup_size
    return out


def measure(families: tuple[str, ...] = FAMILIES, variants: list[glsl_vulkan.Variant] | None = None) -> dict:
    """{"meta": {...}, "families": {family: {variant key: {"vert": figures, "frag": figures}}}}."""
    compiled = compile_all(variants if variants is not None else glsl_vulkan.variants())
    out = {"meta": meta(), "families": {}}
    for fam in families:
        dev = NullDevice(fam)
        try:
            out["meta"].setdefault("devices", {})[fam] = dev.name
            out["meta"]["mesa"] = dev.driver_version
            out["families"][fam] = {c.variant.key: run_pipeline(dev, c) for c in compiled}
        finally:
            dev.close()
    return out


def run_pipeline(dev: NullDevice, c: Compiled, isa: bool = False) -> dict:
    res = dev.pipeline(c.stages(), c.vertex, c.color_targets, isa)
    out = {}
    for name, bit in STAGES.items():
        e = res[bit]
        out[name] = figures(e["stats"], e["subgroup_size"])
        if isa:
            out[name]["isa"] = e["isa"]
    return out


def dump_isa(family: str, variant: glsl_vulkan.Variant, stage: str) -> str:
    """ACO's disassembly of one stage of one variant (the last internal representation RADV gives)."""
    dev = NullDevice(family)
    try:
        reps = run_pipeline(dev, Compiled(variant), isa=True)[stage]["isa"]
    finally:
        dev.close()
    name = next((n for n in reps if "assembly" in n.lower()), list(reps)[-1])
    return reps[name]


def meta() -> dict:
    """The compiler versions: the figures are those of this Mesa and glslang."""
    return {
        "glslang": _first_line([spirv.GLSLANG, "--version"]),
        "glslang_flags": " ".join(spirv.FLAGS),
        "measure": "ACO statistics via VK_KHR_pipeline_executable_properties, RADV null device (RADV_FORCE_FAMILY)",
    }


def _first_line(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout.splitlines()[0].strip()
    except (OSError, IndexError):
        return "?"
