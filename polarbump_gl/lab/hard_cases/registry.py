"""Every hard case, in the order of docs/hard_cases.md's table."""

from __future__ import annotations

from polarbump_gl.lab.hard_cases.case import Case
from polarbump_gl.lab.hard_cases.cases import (
    adversarial,
    degenerate_h,
    degenerate_uvs,
    horizon,
    method_table,
    near_y,
    pole,
    quadrants,
    scales,
    seam,
    tangent_turn,
    texels,
    twist_wrap,
    unit_normals,
    wrap,
)

CASES: dict[str, Case] = {
    c.key: c
    for c in (
        pole.CASE,
        quadrants.CASE,
        wrap.CASE,
        near_y.CASE,
        horizon.CASE,
        degenerate_h.CASE,
        unit_normals.CASE,
        degenerate_uvs.CASE,
        texels.CASE,
        scales.CASE,
        adversarial.CASE,
        seam.CASE,
        twist_wrap.CASE,
        tangent_turn.CASE,
        method_table.CASE,
    )
}


def run_cases(renderer, names) -> dict:
    return {name: CASES[name].measure(renderer) for name in names}
