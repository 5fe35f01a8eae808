"""Hard case 10: Extreme scales (1e-4 and 1e4 units)."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import ALL_METHODS, SIZE, levels
from polarbump_gl.metrics import pixel_error
from polarbump_gl.scene.camera import Camera


def case10_scales(renderer) -> dict:
    """The torus at 1e-4 and 1e4 units, camera scaled with it, against unit scale."""
    sc = builtin_scene("torus")
    out = {}
    unit_frames = {m: renderer.render(sc, m, SIZE, "bilinear") for m in ALL_METHODS}
    for k in (1e-4, 1e4):
        scaled = sc.with_(
            mesh=sc.mesh.transformed(np.diag([k, k, k, 1.0])),
            camera=Camera(sc.camera.eye * k, sc.camera.target * k, sc.camera.up, sc.camera.fov_y),
        )
        row = {}
        for m in ALL_METHODS:
            f = renderer.render(scaled, m, SIZE, "bilinear")
            same = f.mask == unit_frames[m].mask
            row[m] = {
                "max_levels": round(levels(pixel_error(f, unit_frames[m]).max()), 4),
                "coverage_differs_px": int((~same).sum()),
                "finite": bool(np.isfinite(f.color).all()),
            }
        out[f"scale {k:g}"] = row
    return out


def _summary_10(r):
    worst = max(v["max_levels"] for d in r.values() for v in d.values())
    cov = max(v["coverage_differs_px"] for d in r.values() for v in d.values())
    return f"torus at 1e-4 and 1e4 against unit scale, all five methods: max {fmt(worst, 3)} levels, coverage differs in {cov} pixels"


CASE = Case(
    key="10",
    title="Extreme scales (1e-4 and 1e4 units)",
    naive="near/far, tangent thresholds and welding tolerances in absolute units would break at other scales",
    ours=(
        "near/far from the bounds; tangent and weld thresholds relative to "
        "the mesh and UV scale; directions only in the shading"
    ),
    measure=case10_scales,
    summary=_summary_10,
)
