"""The ISA figures as tables: plain text for `render.py isa`, Markdown for the report."""

from __future__ import annotations

# (JSON field, column heading) in the order the tables show them
COLUMNS = (
    ("instructions", "instr"),
    ("busy_cycles", "busy cyc/wave"),
    ("latency", "latency"),
    ("vgprs", "VGPRs"),
    ("presched_vgprs", "VGPRs pre-sched"),
    ("sgprs", "SGPRs"),
    ("presched_sgprs", "SGPRs pre-sched"),
    ("code_size", "code bytes"),
    ("spills", "spills"),
    ("occupancy", "waves/SIMD"),
    ("subgroup_size", "wave"),
)


def cell(fig: dict, field: str) -> str:
    if field == "spills":
        return str(fig.get("spilled_vgprs", 0) + fig.get("spilled_sgprs", 0))
    return str(fig.get(field, "?"))


def text_table(result: dict, stage: str) -> str:
    """One block per family: a row per variant, the columns above, right-aligned."""
    blocks = []
    for fam, rows in result["families"].items():
        head = ["variant"] + [h for _, h in COLUMNS]
        body = [[key] + [cell(r[stage], f) for f, _ in COLUMNS] for key, r in rows.items()]
        widths = [max(len(row[i]) for row in [head] + body) for i in range(len(head))]
        device = result["meta"].get("devices", {}).get(fam, fam)
        lines = [_aligned(row, widths) for row in [head] + body]
        blocks.append("\n".join([f"{stage} shaders, {fam} ({device})", *lines]))
    return "\n\n".join(blocks)


def _aligned(row: list[str], widths: list[int]) -> str:
    return "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths)))


def markdown_table(result: dict, stage: str, families: list[str] | None = None) -> str:
    """Variants as rows, per family busy cycles per wave and VGPRs (pre-scheduling) as columns."""
    fams = families or list(result["families"])
    keys = list(result["families"][fams[0]])
    head = "| variant | " + " | ".join(f"{f} cyc | {f} VGPRs" for f in fams) + " |"
    rule = "| --- |" + " ---: | ---: |" * len(fams)
    rows = [
        f"| {k} | "
        + " | ".join(
            f"{result['families'][f][k][stage]['busy_cycles']} | {result['families'][f][k][stage]['presched_vgprs']}"
            for f in fams
        )
        + " |"
        for k in keys
    ]
    return "\n".join([head, rule, *rows])
