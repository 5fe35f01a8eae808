"""Hard case 1: The pole: N at, and within 1e-3 / 1e-6 of, +-Y."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.geometry.polar_frame import polar_axis
from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import (
    ALL_METHODS,
    SIZE,
    frame_jump_deg,
    frame_rows,
    measure_scene,
    twist_deg,
    unit,
)
from polarbump_gl.lab.hard_cases.probe import probe_to_tangent
from polarbump_gl.lab.hard_cases.scenes import pole_plane, pole_top_scene
from polarbump_gl.lab.method_roles import BASELINE, PAPER_POLAR, SAFE_POLAR, STABLE_POLAR, TWIST_POLAR
from polarbump_gl.reference import frame as reference


def case1_pole(renderer) -> dict:
    """N at, and within 1e-3 / 1e-6 of, +-Y; and a sphere whose (paper's) pole faces the camera."""
    out = {"probe": {}, "plane": {}, "pole_top": {}, "sphere_pole": {}}
    rng = np.random.default_rng(1)
    phi = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    lights = unit(rng.normal(size=(64, 3)))
    for sign in (1.0, -1.0):
        for tilt in (0.0, 1e-3, 1e-6):
            n = unit(np.column_stack([tilt * np.cos(phi), sign * np.ones_like(phi), tilt * np.sin(phi)])).astype(
                np.float32
            )
            if tilt == 0.0:
                n = np.tile(np.float32([0.0, sign, 0.0]), (64, 1))
            key = f"{'+' if sign > 0 else '-'}Y tilt {tilt:g}"
            res = {}
            for m in (PAPER_POLAR, STABLE_POLAR):
                got = probe_to_tangent(renderer, m, n, lights)
                tx = probe_to_tangent(renderer, m, n, np.tile(np.float32([1, 0, 0]), (64, 1)))
                tz = probe_to_tangent(renderer, m, n, np.tile(np.float32([0, 0, 1]), (64, 1)))
                # T in world = row 0 of [T; B; N] = (x'' of e_x, x'' of e_y, x'' of e_z); on the
                # XZ plane its azimuth is atan2(-T.z, T.x); how far it turns over the 64 azimuths
                # of the tiny tilt is the frame's twist at the pole
                az = np.degrees(np.arctan2(-tz[:, 0], tx[:, 0]))
                spread = float(np.ptp(np.degrees(np.unwrap(np.radians(az)))))
                res[m] = {
                    "finite": bool(np.isfinite(got).all()),
                    "T_turn_deg": round(spread, 2),
                    "N_to_z_err": float(np.abs(got[:, 2] - np.sum(n.astype(np.float64) * lights, 1)).max()),
                }
            out["probe"][key] = res
    for tilt in (0.0, 1e-3, 1e-6):
        sc = pole_plane(tilt)
        st = measure_scene(renderer, sc, ALL_METHODS)
        s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
        rows_tbn = frame_rows(BASELINE, sc, s)
        entry = {}
        for m in ALL_METHODS:
            tw = twist_deg(frame_rows(m, sc, s), rows_tbn)
            entry[m] = {
                "finite": st[m]["finite"],
                "method_max": st[m]["method"]["max"],
                "twist_span_deg": round(float(np.ptp(tw)), 2),
                "impl_max": st[m]["implementation"]["max"],
            }
        out["plane"][f"tilt {tilt:g}"] = entry
    for key, sc in (("pole_top", pole_top_scene()), ("sphere_pole", builtin_scene("sphere-pole"))):
        st = measure_scene(renderer, sc, ALL_METHODS)
        s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
        rows_tbn = frame_rows(BASELINE, sc, s)
        for m in ALL_METHODS:
            rows = frame_rows(m, sc, s)
            tw = np.abs(twist_deg(rows, rows_tbn))
            out[key][m] = {
                "finite": st[m]["finite"],
                "frame_jump_deg": round(frame_jump_deg(s, rows), 2),
                "twist_max_deg": round(float(tw.max()), 2),
                "twist_mean_deg": round(float(tw.mean()), 2),
                "method": st[m]["method"],
                "implementation": st[m]["implementation"],
            }
    ax = polar_axis(pole_top_scene().mesh)
    out["pole_top_axis"] = {"axis": [round(float(x), 4) for x in ax.axis], "min_angle_deg": round(ax.min_angle_deg, 3)}
    return out


def _summary_1(r):
    p, pt, sp = r["probe"], r["pole_top"], r["sphere_pole"]
    finite = all(v["finite"] for d in p.values() for v in d.values()) and all(
        v["finite"] for d in r["plane"].values() for v in d.values()
    )
    return (
        f"no NaN/Inf: {'yes' if finite else 'NO'} (N = +-Y exactly, 1e-3, 1e-6; all methods). "
        f"Within 1e-6 of +Y the polar T turns {fmt(p['+Y tilt 1e-06'][PAPER_POLAR]['T_turn_deg'], 0)} deg over the "
        f"tilt's azimuths ({STABLE_POLAR} {fmt(p['+Y tilt 1e-06'][STABLE_POLAR]['T_turn_deg'], 0)}). "
        f"N exactly +Y: GL polar vs float64 reference {fmt(r['plane']['tilt 0'][PAPER_POLAR]['impl_max'])} levels "
        f"(llvmpipe atan(0,0) = 3pi/4, NumPy 0), {STABLE_POLAR} {fmt(r['plane']['tilt 0'][STABLE_POLAR]['impl_max'])}. "
        f"Pole facing the camera (pole-top): adjacent-pixel frame jump polar {fmt(pt[PAPER_POLAR]['frame_jump_deg'], 0)} deg, "
        f"{SAFE_POLAR} {fmt(pt[SAFE_POLAR]['frame_jump_deg'], 1)}, tbn {fmt(pt[BASELINE]['frame_jump_deg'], 1)}; twist vs UV "
        f"frame up to {fmt(pt[PAPER_POLAR]['twist_max_deg'], 0)} deg, lighting error vs tbn max {fmt(pt[PAPER_POLAR]['method']['max'], 0)} / "
        f"p99.9 {fmt(pt[PAPER_POLAR]['method']['p99_9'], 0)} levels ({TWIST_POLAR} {fmt(pt[TWIST_POLAR]['method']['max'])} / "
        f"{fmt(pt[TWIST_POLAR]['method']['p99_9'])}). sphere-pole: {SAFE_POLAR} jump {fmt(sp[SAFE_POLAR]['frame_jump_deg'], 1)} deg "
        f"(tbn {fmt(sp[BASELINE]['frame_jump_deg'], 0)}: the UV pole itself)"
    )


CASE = Case(
    key="1",
    title="The pole: N at, and within 1e-3 / 1e-6 of, +-Y",
    naive=(
        "beta_N = atan2(x, z) is undefined at x = z = 0 and arbitrary next to it: the frame's T turns with the "
        "direction of a 1e-6 tilt; atan(0, 0) is undefined in GLSL (llvmpipe returns 3pi/4)"
    ),
    ours=(
        f"No NaN in any method. {STABLE_POLAR} takes beta = 0 at the pole (defined, same in GL and NumPy). "
        f"{SAFE_POLAR} moves the singular axis off every vertex normal; {TWIST_POLAR} also follows the UV frame (two charts)"
    ),
    measure=case1_pole,
    summary=_summary_1,
)
