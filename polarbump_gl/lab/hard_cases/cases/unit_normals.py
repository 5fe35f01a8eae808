"""Hard case 7: Non-unit interpolated normals."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.lab.hard_cases.case import UNNORM_ANGLE, Case, fmt
from polarbump_gl.lab.hard_cases.measure import ALL_METHODS, SIZE, levels, unit
from polarbump_gl.lab.hard_cases.scenes import make_scene
from polarbump_gl.lab.method_roles import BASELINE, PAPER_POLAR, STABLE_POLAR
from polarbump_gl.methods.registry import get_method
from polarbump_gl.reference import frame as reference


def case7_unit_normals(renderer) -> dict:
    """Interpolated normals on a coarse mesh are shorter than 1: must N be normalised first?"""
    mesh = primitives.uv_sphere(1.0, 12, 6, uv_repeat=(2.0, 1.0), name="coarse sphere")
    sc = make_scene(mesh, (0.0, 0.4, 4.2), (0.35, 0.45, 1.0), name="coarse sphere")
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    corners = mesh.indices[s.triangle]
    raw = np.einsum("pk,pkc->pc", s.bary, mesh.normals[corners])
    length = np.linalg.norm(raw, axis=1)
    out = {"min_length": round(float(length.min()), 4), "methods": {}}
    for m in ALL_METHODS:
        method = get_method(m)
        good, lt_good = reference.fragment(method, sc, s)
        bad, lt_bad = reference.fragment(method, sc, _replace_normal(s, raw))
        gl = renderer.render(sc, m, SIZE, "bilinear")
        ok = np.isfinite(bad).all(axis=1)
        cos = np.clip(np.sum(unit(lt_good[ok]) * unit(lt_bad[ok]), 1), -1, 1)
        out["methods"][m] = {
            "unnormalised_max_levels": round(levels(np.abs(bad[ok] - good[ok]).max()), 3),
            "unnormalised_L''_max_angle_deg": round(float(np.degrees(np.arccos(cos)).max()), 3),
            "unnormalised_nan_pixels": int((~ok).sum()),
            "gl_impl_max_levels": round(levels(np.abs(gl.color[s.mask] - good).max()), 3),
        }
    return out


def _replace_normal(s: reference.Surface, normal) -> reference.Surface:
    from dataclasses import replace

    return replace(s, normal=normal)


def _summary_7(r):
    m = r["methods"]
    return (
        f"coarse 12x6 sphere, |N interpolated| >= {r['min_length']}: not normalising moves the frame by up to "
        f"{fmt(m[BASELINE]['unnormalised_max_levels'], 1)} levels (tbn), {fmt(m[PAPER_POLAR]['unnormalised_max_levels'], 1)} "
        f"(polar, L'' off by {fmt(m[PAPER_POLAR][UNNORM_ANGLE], 1)} deg), "
        f"{fmt(m[STABLE_POLAR]['unnormalised_max_levels'], 0)} ({STABLE_POLAR}: L'' shrinks with |N|, the specular "
        f"power amplifies it). Normalised (what scene.frag does): GL vs reference <= "
        f"{fmt(max(v['gl_impl_max_levels'] for v in m.values()), 3)} levels"
    )


CASE = Case(
    key="7",
    title="Non-unit interpolated normals",
    naive=(
        "interpolated unit normals are shorter than 1 inside a triangle: asin(y) "
        "and length(xz) are then the angles of a different vector"
    ),
    ours="scene.frag normalises N (one inversesqrt) before any method takes its angles; the reference does the same",
    measure=case7_unit_normals,
    summary=_summary_7,
)
