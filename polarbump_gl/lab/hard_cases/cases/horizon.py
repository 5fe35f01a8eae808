"""Hard case 5: Grazing and back-facing light."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import ALL_METHODS, SIZE, levels
from polarbump_gl.lab.method_roles import BASELINE
from polarbump_gl.metrics import error_stats
from polarbump_gl.reference import frame as reference
from polarbump_gl.reference import kernels, shading
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.vectors import dot


def case5_horizon(renderer) -> dict:
    """L.N = 0 and L below the horizon: no direct light; no sparkles at the terminator."""
    out = {"plane": {}, "terminator": {}}
    base = np.array(Material().base_color)
    plane = builtin_scene("plane")
    for label, l in (("L.N = 0", (0.6, 0.8, 0.0)), ("L.N = 0 along x", (1.0, 0.0, 0.0)), ("L below", (0.3, 0.2, -0.5))):
        sc = plane.with_(light=Light(np.array(l)))
        row = {}
        for m in ALL_METHODS:
            f = renderer.render(sc, m, SIZE, "bilinear")
            ambient_only = sc.light.ambient * base
            row[m] = float(np.abs(f.color[f.mask] - ambient_only).max())
        out["plane"][label] = row
    sc = builtin_scene("sphere-equator").with_(light=Light(np.array([1.0, 0.0, 0.0])))
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    n_dot_l = dot(s.normal, sc.light.direction)
    ambient_only = sc.light.ambient * base
    for m in ALL_METHODS:
        gl = renderer.render(sc, m, SIZE, "bilinear")
        ref = reference.render(renderer, sc, m, SIZE)
        lit_gl = np.abs(gl.color[gl.mask] - ambient_only).max(axis=1) > 1e-6
        lit_ref = np.abs(ref.color[ref.mask] - ambient_only).max(axis=1) > 1e-6
        out["terminator"][m] = {
            "lit_beyond_horizon": int(np.sum(lit_gl & (n_dot_l < 0))),  # sparkles: must be 0
            "gate_disagreements": int(np.sum(lit_gl != lit_ref)),
            "impl_max_levels": round(error_stats(gl, ref)["all"]["max_levels"], 3),
        }
    # what the gate prevents: bumps beyond the terminator that face the light
    ts = kernels.tangent_space(BASELINE, s, sc)
    l_t = kernels.to_tangent(BASELINE, ts, np.broadcast_to(sc.light.direction, s.normal.shape))
    n_map = shading.sample_normal(sc.material.normal_map, s.uv)
    ungated = np.maximum(dot(n_map, l_t), 0.0) * sc.material.kd * base.max()
    beyond = n_dot_l < 0
    out["without_gate"] = {
        "pixels_lit_beyond_horizon": int(np.sum(beyond & (ungated > 1 / 255))),
        "max_levels": round(levels(ungated[beyond].max()), 2),
        "pixels_beyond_horizon": int(beyond.sum()),
    }
    return out


def _summary_5(r):
    worst_plane = max(v for d in r["plane"].values() for v in d.values())
    t = r["terminator"]
    return (
        f"plane with L.N = 0 or L below: every pixel ambient only (max deviation {fmt(worst_plane)}, all methods). "
        f"Sphere lit from the side: pixels lit beyond the horizon {max(v['lit_beyond_horizon'] for v in t.values())}, "
        f"GL/reference gate disagreements {max(v['gate_disagreements'] for v in t.values())}; without the gate "
        f"{r['without_gate']['pixels_lit_beyond_horizon']} of {r['without_gate']['pixels_beyond_horizon']} pixels beyond "
        f"it would sparkle, up to {fmt(r['without_gate']['max_levels'], 0)} levels"
    )


CASE = Case(
    key="5",
    title="Grazing and back-facing light",
    naive=(
        "with a normal map, bumps beyond the geometric horizon face the light "
        "and light up (sparkles along the terminator)"
    ),
    ours="blinn_phong gates direct light on L''.z = N.L > 0 (a comparison, so an undefined H cannot leak)",
    measure=case5_horizon,
    summary=_summary_5,
)
