"""ACO busy cycles on the light-count axis: every method's variant for a built-in scene under 1, 2,
4 and 8 punctual lights (builtin/lit_scenes.py: kinds cycling directional, point, spot), under
blinn-phong and pbr, compiled as the renderer would build it for that scene, and what the figures
answer (the normal transform's share of a fragment, where each tangent-space method falls behind
tbn-world, polar-world-lean's lead). docs/data/isa.json's one-light figures are not touched: these
variants have their own keys, "method@model/count".
"""

from __future__ import annotations

from polarbump_gl.builtin.lit_scenes import lit_scene
from polarbump_gl.gl.lights import light_defines
from polarbump_gl.lab.isa import glsl_vulkan, measure
from polarbump_gl.lab.isa.vulkan import NullDevice
from polarbump_gl.lab.method_roles import FETCH, FLOORS, WORLD_BASE, WORLD_POLAR
from polarbump_gl.methods.record import Method
from polarbump_gl.methods.registry import METHODS

COUNTS = (1, 2, 4, 8)
MODELS = ("blinn-phong", "pbr")
BASELINE = WORLD_BASE  # the world-space matrix engines ship: every ratio is to it
FAMILIES = ("navi21", "vega10")  # an RDNA and a GCN family: their issue models differ most


def key(method: str, model: str, count: int) -> str:
    return f"{method}@{model}/{count}"


def lit_methods(count: int, methods: list[Method] | None = None) -> list[Method]:
    """The methods that draw `count` lights: a vertex-lit one interpolates one directional light."""
    return [m for m in methods or list(METHODS.values()) if count == 1 or not m.has("vertex-lit")]


def variants(
    methods: list[Method] | None = None,
    counts: tuple[int, ...] = COUNTS,
    models: tuple[str, ...] = MODELS,
    base: str = "default",
    unroll: bool = False,
) -> list[glsl_vulkan.Variant]:
    """One variant per (model, count, method): the light counts as light_defines gives them for
    lit_scene's lights, and the per-mesh flags the scene's mesh selects (polar-world's charts);
    `unroll`: the light loop marked [[unroll]]."""
    out = []
    for model in models:
        for count in counts:
            scene = lit_scene(base, count, model)
            lights = light_defines(scene.punctual_lights())
            for m in lit_methods(count, methods):
                flags = m.scene_flags(scene) if m.scene_flags is not None else ()
                out.append(glsl_vulkan.Variant(key(m.name, model, count), m, (*flags, *lights), model, unroll))
    return out


def measure_axis(
    families: tuple[str, ...] = FAMILIES,
    methods: list[Method] | None = None,
    counts: tuple[int, ...] = COUNTS,
    models: tuple[str, ...] = MODELS,
) -> dict:
    """{"meta", "families": {family: {key: {"vert", "frag"}}}} as measure.measure gives, for the
    variants with the light loop unrolled: ACO's static estimate does not know a loop's trip count
    (a kept loop gives the same figure at 4 and 8 lights), so only unrolled code follows the count.
    Each fragment figure has "loop": whether the renderer's own build (no [[unroll]]) keeps the
    loop, and "built_busy_cycles": that build's figure."""
    built = measure.compile_all(variants(methods, counts, models))
    unrolled = measure.compile_all(variants(methods, counts, models, unroll=True))
    out: dict = {"meta": measure.meta(), "families": {}}
    for fam in families:
        dev = NullDevice(fam)
        try:
            out["meta"].setdefault("devices", {})[fam] = dev.name
            out["meta"]["mesa"] = dev.driver_version
            rows = {}
            for b, u in zip(built, unrolled):
                as_built = measure.run_pipeline(dev, b, isa=True)["frag"]
                nir = next((t for n, t in as_built["isa"].items() if n.startswith("NIR")), "")
                r = measure.run_pipeline(dev, u)
                r["frag"]["loop"] = "loop {" in nir
                r["frag"]["built_busy_cycles"] = as_built["busy_cycles"]
                rows[u.variant.key] = r
            out["families"][fam] = rows
        finally:
            dev.close()
    return out


def frag_cycles(result: dict, family: str, method: str, model: str, count: int) -> int | None:
    row = result["families"][family].get(key(method, model, count))
    return row["frag"]["busy_cycles"] if row else None


def looped(result: dict, family: str, method: str, model: str, count: int) -> bool:
    row = result["families"][family].get(key(method, model, count))
    return bool(row and row["frag"].get("loop"))


def tangent_space_names() -> list[str]:
    return [m.name for m in METHODS.values() if m.has("tangent-space") and m.name not in FLOORS]


def _ratio(result: dict, fam: str, name: str, model: str, count: int) -> float | None:
    c, b = frag_cycles(result, fam, name, model, count), frag_cycles(result, fam, BASELINE, model, count)
    return c / b if c is not None and b else None


def normal_share(result: dict, fam: str, model: str, count: int) -> float:
    """The share of a tbn-world fragment the normal transform takes: tbn-world against fetch
    (which reads the map's normal and lights it untransformed), in busy cycles."""
    b, f = frag_cycles(result, fam, BASELINE, model, count), frag_cycles(result, fam, FETCH, model, count)
    assert b is not None and f is not None
    return (b - f) / b


def _ratios(result: dict, fam: str, name: str, model: str) -> str:
    """x tbn-world at each count the method draws."""
    return ", ".join(f"{r:.2f}" for c in COUNTS if (r := _ratio(result, fam, name, model, c)) is not None)


def behind_clause(name: str, ratios: dict[int, float]) -> str:
    """`name from N (x at each count)`: the first light count at which `name` costs more than
    BASELINE, from {count: ratio to it} over the counts it draws (the vertex-lit ones: 1 only);
    the ACO and the llvmpipe answers both read it."""
    first = next((c for c in COUNTS if c in ratios and ratios[c] > 1.0), None)
    xs = ", ".join(f"{ratios[c]:.2f}" for c in COUNTS if c in ratios)
    return f"{name} " + (f"from {first}" if first else f"never (to {max(ratios)})") + f" ({xs})"


def behind_line(where: str, model: str, ratios_of) -> str:
    """The answer line for one model: each tangent-space method's behind_clause, its ratios from
    ratios_of(name) ({count: x BASELINE}); `where` prefixes the heading (the ACO family, or "")."""
    parts = "; ".join(behind_clause(name, ratios_of(name)) for name in tangent_space_names())
    head = f"{where}, where" if where else "Where"
    return (
        f"- **{head} each tangent-space method falls behind {BASELINE} under {model}** "
        f"(x {BASELINE} at 1, 2, 4, 8 lights): {parts}."
    )


def report(result: dict, command: str) -> str:
    """The Markdown section: per family and model a table of fragment busy cycles per wave (x
    tbn-world), then the answers, each figure from `result`."""
    m = result["meta"]
    fams = list(result["families"])
    lines = [
        "## ACO busy cycles by light count",
        "",
        f"Written by `{command}` (Mesa {m['mesa']} RADV/ACO on a null device, {m['glslang']}; "
        "`polarbump_gl/lab/isa/light_axis.py`). Each variant is the one the renderer builds for the scene above "
        "(the light counts per kind as `gl/lights.py` defines them, the mesh's per-mesh flags), compiled for "
        f"{', '.join(fams)}. Fragment busy cycles per wave (ACO's static inverse throughput, not a measured time: "
        f"docs/benchmark.md's GPU-code section says what it models), and x {BASELINE} at the same count. "
        "Deterministic: the same compiler gives the same figures. The light loop is marked `[[unroll]]` "
        "(`polarbump_gl/lab/isa/glsl_vulkan.py`): where NIR keeps a loop, ACO's static estimate does not know its "
        "trip count (a kept loop can give the same figure at 4 and 8 lights), so only unrolled code "
        "follows the light count. **`loop`** marks a variant whose build as the renderer makes it keeps the loop; "
        "where it does not, the figure is that build's. A kept loop is what a driver running our GLSL would run, "
        "so on hardware those variants also pay the loop's overhead, which this estimate does not show.",
        "",
    ]
    for fam in fams:
        for model in MODELS:
            lines += [
                f"### {fam}, {model}",
                "",
                "| method | " + " | ".join(f"{c} light{'s' if c > 1 else ''}" for c in COUNTS) + " |",
                "| --- |" + " ---: |" * len(COUNTS),
            ]
            for name in METHODS:
                cells = []
                for c in COUNTS:
                    cyc, r = frag_cycles(result, fam, name, model, c), _ratio(result, fam, name, model, c)
                    mark = " loop" if looped(result, fam, name, model, c) else ""
                    cells.append(f"{cyc}{mark} ({r:.2f}x)" if cyc is not None and r is not None else "-")
                lines.append(f"| {name} | " + " | ".join(cells) + " |")
            lines.append("")
    lines += [
        "### What the ACO figures answer",
        "",
        f"{FETCH} takes each light's vectors into its frame with one dot product each (its chunk's `to_tangent`), so "
        f"{BASELINE} minus {FETCH} is the normal transform less those dots: the one-light figure is the transform's "
        "share; at more lights the dots grow with the count and the difference shrinks below the transform's cost.",
        "",
    ]
    for fam in fams:
        for model in MODELS:
            shares = ", ".join(f"{c}: {100 * normal_share(result, fam, model, c):.0f} %" for c in COUNTS)
            lines.append(
                f"- **{fam}, share of a {model} fragment the normal transform takes** ({BASELINE} against "
                f"{FETCH}, busy cycles), by light count: {shares}."
            )
    for fam in fams:
        for model in MODELS:
            lines.append(
                behind_line(
                    fam,
                    model,
                    lambda name, fam=fam, model=model: {
                        c: r for c in COUNTS if (r := _ratio(result, fam, name, model, c)) is not None
                    },
                )
            )
    for fam in fams:
        for name in WORLD_POLAR:
            per_model = "; ".join(f"{model} {_ratios(result, fam, name, model)}" for model in MODELS)
            lines.append(f"- **{fam}, {name} against {BASELINE}** at 1, 2, 4, 8 lights: {per_model}.")
    return "\n".join(lines) + "\n"
