"""Hard case seam: Angle interpolation and the 2pi jump at beta = +-pi (seam facing the camera)."""

from __future__ import annotations

import numpy as np

from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import ALL_METHODS, SIZE, frame_jump_deg, frame_rows, rounded_levels
from polarbump_gl.lab.hard_cases.scenes import seam_scene
from polarbump_gl.lab.method_roles import BASELINE, PAPER_POLAR, STABLE_POLAR, TWIST_POLAR, VERTEX_POLAR
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.metrics import measure_methods, pixel_error
from polarbump_gl.reference import frame as reference


def seam(renderer) -> dict:
    """The UV seam (duplicated vertices, u = 0 | 1) and beta = +-pi face the camera."""
    sc = seam_scene()
    methods = ALL_METHODS + ((VERTEX_POLAR,) if _has(VERTEX_POLAR) else ())
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    beta = np.arctan2(s.normal[:, 0], s.normal[:, 2])
    near_seam = np.abs(np.abs(beta) - np.pi) < np.radians(6.0)  # within ~2 cells of the seam
    out = {"seam_pixels": int(near_seam.sum())}
    for p in measure_methods(renderer, sc, methods, SIZE):
        m = p.method.name
        e = pixel_error(p.gl, p.ref_tbn)[s.mask] * 255
        entry = {
            "implementation": rounded_levels(p.implementation),
            "method": rounded_levels(p.error),
            "method_max_at_seam": round(float(e[near_seam].max()), 3),
        }
        if m in ALL_METHODS:
            entry["frame_jump_deg"] = round(frame_jump_deg(s, frame_rows(m, sc, s)), 2)
        out[m] = entry
    return out


def _has(name: str) -> bool:
    return name in METHODS


def _summary_seam(r):
    return (
        f"seam facing the camera ({r['seam_pixels']} pixels within 6 deg of beta = +-pi): method error at the seam "
        f"polar {fmt(r[PAPER_POLAR]['method_max_at_seam'], 3)}, {STABLE_POLAR} {fmt(r[STABLE_POLAR]['method_max_at_seam'], 3)}, "
        f"{TWIST_POLAR} {fmt(r[TWIST_POLAR]['method_max_at_seam'], 3)} levels; implementation error <= "
        f"{fmt(max(r[m]['implementation']['max'] for m in ALL_METHODS), 3)}; frame jump {TWIST_POLAR} "
        f"{fmt(r[TWIST_POLAR]['frame_jump_deg'], 1)} deg (= tbn {fmt(r[BASELINE]['frame_jump_deg'], 1)})"
    )


CASE = Case(
    key="seam",
    title="Angle interpolation and the 2pi jump at beta = +-pi (seam facing the camera)",
    naive="angles interpolated across a triangle that straddles beta = +-pi sweep the long way round",
    ours=(
        f"no method here interpolates beta: the angles come from the interpolated N per fragment; {TWIST_POLAR} "
        "interpolates its twist as (cos, sin) and renormalises"
    ),
    measure=seam,
    summary=_summary_seam,
)
