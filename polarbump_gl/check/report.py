"""Findings, the report they make, its table, its JSON document and that document's schema.

Each finding has a severity (info, warning, error), the figure that is its evidence and the
fix (the option to pass, or the step to take in the baking tool). The exit code is a linter's:
0 when clean, 1 when any finding is a warning or worse (bad input is 2, raised as InputError).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from polarbump_gl.formats.schema import NULL, STR, Enum, Int, ListOf, MapOf, Num, Obj, OneOf

SEVERITIES = ("info", "warning", "error")


@dataclass
class Finding:
    check: str  # green-channel, tangent-basis, seams, mirrored-w, texels
    severity: str
    material: str
    message: str
    evidence: dict  # name -> number or text: the figure the finding rests on
    fix: str
    picture: Callable[[], np.ndarray] | None = field(default=None, repr=False)  # (H, W, 3) uint8
    image: str | None = None  # where --images wrote the picture

    @property
    def at_least_warning(self) -> bool:
        return SEVERITIES.index(self.severity) >= 1


@dataclass
class Report:
    asset: str
    materials: list[dict]  # {"name", "normal_map", "measured": {check: figures}}
    findings: list[Finding]

    @property
    def exit_code(self) -> int:
        return 1 if any(f.at_least_warning for f in self.findings) else 0

    def table(self) -> str:
        rows = [("severity", "check", "material", "finding", "fix")]
        for f in sorted(self.findings, key=lambda f: -SEVERITIES.index(f.severity)):
            rows.append((f.severity, f.check, f.material, f.message, f.fix))
        if len(rows) == 1:
            return f"{self.asset}: clean ({len(self.materials)} normal-mapped material(s) checked)"
        widths = [max(len(r[i]) for r in rows) for i in range(4)]
        lines = ["  ".join(c.ljust(w) for c, w in zip(r[:4], widths)) + "  " + r[4] for r in rows]
        lines.insert(1, "  ".join("-" * w for w in widths) + "  ---")
        worst = sum(f.at_least_warning for f in self.findings)
        lines.append(f"{self.asset}: {worst} finding(s) at warning or above, {len(self.findings) - worst} note(s)")
        return "\n".join(lines)

    def as_json(self) -> dict:
        return {
            "asset": self.asset,
            "exit_code": self.exit_code,
            "materials": self.materials,
            "findings": [
                {
                    "check": f.check,
                    "severity": f.severity,
                    "material": f.material,
                    "message": f.message,
                    "evidence": f.evidence,
                    "fix": f.fix,
                    "image": f.image,
                }
                for f in self.findings
            ],
        }


_FIGURE = OneOf(Num(), STR, NULL)
FINDING = Obj(
    {
        "check": Enum(("green-channel", "tangent-basis", "seams", "mirrored-w", "texels")),
        "severity": Enum(SEVERITIES),
        "material": STR,
        "message": STR,
        "evidence": MapOf(_FIGURE),
        "fix": STR,
        "image": OneOf(STR, NULL),
    },
    extra=False,
)
MATERIAL = Obj({"name": STR, "normal_map": OneOf(STR, NULL), "measured": MapOf(MapOf(_FIGURE))}, extra=False)
# What `render.py check --json` writes (formats/schema.py), held by tests/test_check.py.
REPORT = Obj(
    {"asset": STR, "exit_code": Int(0, 1), "materials": ListOf(MATERIAL), "findings": ListOf(FINDING)}, extra=False
)
