"""The benchmark report's GPU-code section, from the ISA JSON (`render.py isa --json`) and a bench result.

Every number comes from the two inputs; the sentences that interpret them are chosen by the numbers.
`drawn` maps each scene to the variant key its mesh selects per method (polar-world's one or two
charts), which the bench side computes from its scenes.
"""

from __future__ import annotations

from polarbump_gl.lab.isa import table
from polarbump_gl.lab.method_roles import (
    FLOORS,
    PAPER_POLAR,
    PAPER_TBN,
    STABLE_POLAR,
    VERTEX_BASE,
    WORLD_BASE,
    WORLD_POLAR,
)
from polarbump_gl.methods.registry import METHODS

LEVEL = 1.0  # one 8-bit level: the bar for "within the reference", as the bench's analysis
# The methods the sentences compare, by role (lab/method_roles.py: chosen by the records' tags).
BASE = WORLD_BASE  # the engines' method
EQ1, EQ5, STABLE = PAPER_TBN, PAPER_POLAR, STABLE_POLAR
# the frame estimate's rows: the paper's two, what engines ship, and the world-space polar methods
ESTIMATED = (EQ1, BASE, VERTEX_BASE, EQ5, *WORLD_POLAR)
NAMES = {"gfx1100": "RDNA3", "navi21": "RDNA2", "navi10": "RDNA1", "vega10": "GCN5", "polaris10": "GCN4"}

WHAT = (
    "**What these figures are.** ACO, the shader compiler of Mesa's RADV Vulkan driver, compiled each variant for "
    "each AMD family on a null device (`RADV_FORCE_FAMILY`: no GPU, nothing runs) and reported its statistics "
    "through `VK_KHR_pipeline_executable_properties`. *Busy cycles* are ACO's *inverse throughput*: its static "
    "estimate of the cycles one SIMD spends issuing one wave of the shader, from a per-instruction issue model of "
    "that family (GCN issues a wave64 over four cycles on a SIMD16, RDNA in one or two on a SIMD32). *Latency* is "
    "the same wave's issue plus stall cycles alone on the SIMD. They are a compiler's estimate for one wave, **not a "
    "measured frame time**: no memory system, a fixed guess for texture latency, no other waves. Per fragment and "
    "per vertex = busy cycles per wave / the wave size RADV chose for the stage (the `wave` column of `render.py isa`)."
)
MODEL = (
    "**How ACO counts** (Mesa 22.3, `aco_statistics.cpp`): busy cycles are the most any one unit of the SIMD is "
    "used, summed over the program: on RDNA a VALU instruction uses the VALU one cycle per 32 lanes (two for a "
    "wave64, which RADV uses for fragments here) and a transcendental (rsq, exp, log) also four cycles per 32 lanes "
    "of a separate unit; on GCN every VALU instruction takes four cycles and a transcendental sixteen. Code under a "
    "divergent branch is weighted 0.75 (lanes assumed to skip it a quarter of the time), its else-only part 0.25 "
    "of that. Every fragment shader here is VALU-bound, so its busy cycles are close to twice (RDNA) or four times "
    "(GCN) its weighted VALU instruction count. docs/isa.md breaks the folded world-space polar method down "
    "instruction by instruction against the world-space matrix."
)
MODEL_WRONG = (
    "Where this model is known to be wrong: (1) **texture latency**: a sample takes hundreds of cycles, hidden only "
    "when enough other waves are resident; ACO's figure charges a wave its issue cycles, not the wait; (2) "
    "**bandwidth**: vertex fetch (bytes per vertex), texture and render-target traffic (RGBA32F here) can bound a "
    "frame before the SIMDs do; (3) **occupancy**: waves per SIMD follow from VGPRs, and below the number needed to "
    "hide latency a frame slows although busy cycles do not change; (4) fragments are shaded in 2x2 quads and waves "
    "are filled only partly at triangle edges, so a frame shades more lanes than covered pixels (more so on the "
    "dense mesh's small triangles); (5) vertices are counted once each (an ideal post-transform cache); RADV's "
    "NGG vertex shader also culls. The estimate is in SIMD-cycles; a time would divide by the SIMD count and clock."
)


def per_lane(fig: dict) -> float:
    return fig["busy_cycles"] / fig["subgroup_size"]


def worst_p99(bench: dict | None, method: str) -> float | None:
    if not bench:
        return None
    vals = [s["results"][method]["method"]["p99"] for s in bench["scenes"].values() if method in s["results"]]
    return max(vals) if vals else None


def drawn_keys(isa: dict, drawn: dict, method: str) -> list[str]:
    """The ISA variants the benchmark scenes draw for `method` (its default where no scene is known)."""
    keys = sorted({d.get(method, method) for d in drawn.values()}) or [method]
    return [k for k in keys if k in next(iter(isa["families"].values()))]


def busiest(isa: dict, fam: str, drawn: dict, method: str, stage: str = "frag") -> dict:
    """The drawn variant with the most busy cycles: a method's cost on the benchmark scenes."""
    rows = isa["families"][fam]
    return max((rows[k][stage] for k in drawn_keys(isa, drawn, method)), key=lambda f: f["busy_cycles"])


def methods_of(isa: dict) -> list[str]:
    return [k for k in next(iter(isa["families"].values())) if "+" not in k]


def pareto(points: dict[str, tuple[float, float]]) -> list[str]:
    """Names not dominated in (error, cost), both lower better, by cost."""
    front = [
        n
        for n, (e, c) in points.items()
        if not any((e2 <= e and c2 <= c) and (e2 < e or c2 < c) for n2, (e2, c2) in points.items() if n2 != n)
    ]
    return sorted(front, key=lambda n: points[n][1])


def fronts(isa: dict, bench: dict, drawn: dict) -> dict[str, list[str]]:
    out = {}
    for fam in isa["families"]:
        pts = {
            m: (worst_p99(bench, m), busiest(isa, fam, drawn, m)["busy_cycles"])
            for m in methods_of(isa)
            if m not in FLOORS and worst_p99(bench, m) is not None
        }
        out[fam] = pareto(pts)
    return out


def correct_polar(isa: dict, bench: dict | None, drawn: dict) -> list[str]:
    """Polar methods within one level of tbn on every benchmark scene (all polar ones without a bench result)."""
    polar = [m for m in methods_of(isa) if m in METHODS and METHODS[m].has("polar-family")]
    return [m for m in polar if bench is None or (worst_p99(bench, m) is not None and worst_p99(bench, m) <= LEVEL)]


def _cost_table(isa: dict, bench: dict | None, drawn: dict, scene: str | None) -> list[str]:
    fams = list(isa["families"])
    head = "| variant | bytes/vertex | llvmpipe ms | method p99, worst scene | " + " | ".join(
        f"{f} frag / vert" for f in fams
    )
    lines = [head + " |", "| --- | ---: | ---: | ---: |" + " ---: |" * len(fams)]
    for m in methods_of(isa):
        r = (bench or {}).get("scenes", {}).get(scene, {}).get("results", {}).get(m) if scene else None
        bpv = ((bench or {}).get("methods", {}).get(m) or {}).get("bytes_per_vertex")
        p99 = worst_p99(bench, m)
        cells = [
            f"{per_lane(busiest(isa, f, drawn, m)):.2f} / {per_lane(busiest(isa, f, drawn, m, 'vert')):.2f}"
            for f in fams
        ]
        lines.append(
            f"| {m} | {bpv if bpv is not None else '–'} | {_f(r['time']['median_ms']) if r else '–'} | "
            f"{_f(p99) if p99 is not None else '–'} | " + " | ".join(cells) + " |"
        )
    return lines


def _f(x: float, d: int = 2) -> str:
    return f"{x:.{d}f}"


def claim(isa: dict, bench: dict | None, drawn: dict) -> list[str]:
    """The paper's eq. 5 against eq. 1, and the best correct polar variant against tbn-world, per family."""
    lines = [f"| family | {EQ5} / {EQ1} | {STABLE} / {EQ1} | best correct polar | its / {BASE} | VGPRs: it, {BASE} |"]
    lines.append("| --- | ---: | ---: | --- | ---: | ---: |")
    ratios, best_ratios = [], []
    good = correct_polar(isa, bench, drawn)
    for fam in isa["families"]:

        def cyc(m: str, fam: str = fam) -> int:
            return busiest(isa, fam, drawn, m)["busy_cycles"]

        r = cyc(EQ5) / cyc(EQ1)
        ratios.append(r)
        best = min(good, key=cyc) if good else None
        if best:
            br = cyc(best) / cyc(BASE)
            best_ratios.append((fam, best, br))
            vg = f"{busiest(isa, fam, drawn, best)['presched_vgprs']}, {busiest(isa, fam, drawn, BASE)['presched_vgprs']}"
        lines.append(
            f"| {fam} ({NAMES.get(fam, '?')}) | {_f(r)} | {_f(cyc(STABLE) / cyc(EQ1))} | "
            + (f"`{best}` | {_f(br)} | {vg} |" if best else "– | – | – |")
        )
    verdict = "costs more than" if min(ratios) > 1 else "costs less than" if max(ratios) < 1 else "is mixed against"
    text = [
        "",
        f"On this code the paper's eq. 5 (`{EQ5}`, asin/atan2 and native sin/cos per fragment) {verdict} eq. 1 "
        f"(`{EQ1}`): {_f(min(ratios))}–{_f(max(ratios))}× its fragment busy cycles. The paper's speed-up does not "
        "come from the equations it counts."
        if min(ratios) > 1
        else "",
    ]
    if best_ratios:
        wins = [f for f, _, br in best_ratios if br < 1]
        text.append(
            f"The cheapest polar method within one level of `{EQ1}` on every benchmark scene costs "
            + ", ".join(f"{f} {_f(br)}×" for f, _, br in best_ratios)
            + f" `{BASE}`'s fragment busy cycles: "
            + (
                "fewer on every family."
                if len(wins) == len(best_ratios)
                else f"fewer on {', '.join(wins) or 'no family'}."
            )
            + " VGPRs are pre-scheduling demand; a variant with more only loses occupancy where VGPRs are the limit."
        )
    return lines + text


def frame_estimate(isa: dict, bench: dict, drawn: dict, methods: tuple[str, ...]) -> list[str]:
    fams = list(isa["families"])
    w, h = bench["meta"]["config"]["size"]
    lines = [
        f"Millions of SIMD-cycles per frame at {w}x{h}: covered pixels × fragment busy cycles per fragment + "
        "vertices × vertex busy cycles per vertex (per wave / wave size), the scene's drawn variant.",
        "",
        "| scene | fragments | vertices | variant | " + " | ".join(fams) + " |",
        "| --- | ---: | ---: | --- |" + " ---: |" * len(fams),
    ]
    known = next(iter(isa["families"].values()))
    for sname, s in bench["scenes"].items():
        for m in (m for m in methods if m in known):
            key = drawn.get(sname, {}).get(m, m)
            cells = []
            for f in fams:
                r = isa["families"][f][key]
                cells.append(
                    _f((s["covered_pixels"] * per_lane(r["frag"]) + s["vertices"] * per_lane(r["vert"])) / 1e6)
                )
            lines.append(
                f"| {sname} | {s['covered_pixels']:,} | {s['vertices']:,} | {key} | " + " | ".join(cells) + " |"
            )
    return lines


def section(isa: dict, bench: dict | None, drawn: dict, plot_name: str | None, source: str | None = None) -> str:
    """source: where the bench figures come from when not the page's own run (isa_section's command)."""
    m = isa["meta"]
    fams = list(isa["families"])
    scene = next(iter((bench or {}).get("scenes", {})), None)
    parts = [
        f"From `docs/data/isa.json`, written by `python render.py isa --json docs/data/isa.json` (Mesa {m['mesa']} "
        f"RADV/ACO, {m['glslang']}, `glslangValidator {m['glslang_flags']}`; the shaders exactly as the GL renderer "
        "assembles them, only `#version 450` and explicit locations added: `polarbump_gl/lab/isa/`). `bench --docs` "
        "renders this section from that file and the run above; rerun the command after a shader edit.",
        "",
        WHAT,
        "",
        MODEL,
        "",
        "### Busy cycles per fragment and per vertex, beside llvmpipe",
        "",
        f"llvmpipe ms: scene `{scene}` of {source or 'the run above'}; errors: the worst benchmark scene. A method "
        "whose variant depends on the mesh shows the costlier variant the scenes draw.",
        "",
        *_cost_table(isa, bench, drawn, scene),
        "",
        "### Fragment shaders: busy cycles per wave and VGPRs before scheduling",
        "",
        table.markdown_table(isa, "frag", fams),
        "",
    ]
    if bench:
        parts += ["### The Pareto front: method error against fragment busy cycles", ""]
        parts += [
            f"- {f} ({NAMES.get(f, '?')}): " + " → ".join(f"`{n}`" for n in fr)
            for f, fr in fronts(isa, bench, drawn).items()
        ]
        parts += [
            "",
            f"![method error against fragment busy cycles]({plot_name})"
            if plot_name
            else "No plot: matplotlib is not installed.",
            "",
        ]
    parts += ["### The paper's claim, on GPU code", "", *claim(isa, bench, drawn), ""]
    if bench:
        parts += [
            "### A frame from the figures",
            "",
            *frame_estimate(isa, bench, drawn, ESTIMATED),
            "",
        ]
    parts += [MODEL_WRONG]
    return "\n".join(parts)
