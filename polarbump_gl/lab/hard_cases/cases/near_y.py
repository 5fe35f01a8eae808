"""Hard case 4: L or H within 1e-4 of +-Y in float32."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.lab.hard_cases.case import ANGLE, EXAMPLE, Case, fmt
from polarbump_gl.lab.hard_cases.measure import SIZE, exact_polar, unit
from polarbump_gl.lab.hard_cases.probe import probe, probe_to_tangent
from polarbump_gl.lab.method_roles import PAPER_POLAR, SAFE_POLAR, STABLE_POLAR
from polarbump_gl.metrics import error_stats
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.light import Light


def case4_near_y(renderer) -> dict:
    """L (or H: the same to_tangent call) within 1e-3 .. 1e-5 of +-Y, in float32."""
    rng = np.random.default_rng(4)
    k = 1024
    n = unit(rng.normal(size=(k, 3))).astype(np.float32)
    phi = rng.uniform(0, 2 * np.pi, k)
    out = {}
    for eps in (1e-3, 1e-4, 1e-5):
        for sign in (1.0, -1.0):
            v = unit(np.column_stack([eps * np.cos(phi), sign * np.ones(k), eps * np.sin(phi)])).astype(np.float32)
            want = exact_polar(n, v)
            row = {}
            for m in (PAPER_POLAR, STABLE_POLAR):
                err = np.abs(probe_to_tangent(renderer, m, n, v) - want).max(axis=1)
                # err / eps: the share of L's horizontal part (length eps) that is lost
                row[m] = {"max_err": float(err.max()), "err_over_eps": round(float(err.max() / eps), 4)}
            out[f"{'+' if sign > 0 else '-'}Y eps {eps:g}"] = row
    # the example in docs/method.md: L = normalize(1e-4, 1, 0), N = +Z: L''.x should be 1e-4 (R = I)
    n1, l1 = np.float32([[0.0, 0.0, 1.0]]), unit(np.array([[1e-4, 1.0, 0.0]])).astype(np.float32)
    out["example_L''"] = {
        m: [float(x) for x in probe_to_tangent(renderer, m, n1, l1)[0]] for m in (PAPER_POLAR, STABLE_POLAR)
    }
    out["example_exact"] = [float(x) for x in exact_polar(n1, l1)[0]]
    # the whole frame: light within 1e-4 of +Y on the sphere, GL against the float64 reference
    sc = builtin_scene("sphere-equator")
    sc = sc.with_(light=Light(np.array([1e-4, 1.0, 0.0])))
    out["render_light_1e-4_from_Y"] = {}
    for m in (PAPER_POLAR, STABLE_POLAR):
        gl = renderer.render(sc, m, SIZE, "bilinear", write_light_t=True)
        ref = reference.render(renderer, sc, m, SIZE)
        st = error_stats(gl, ref)
        out["render_light_1e-4_from_Y"][m] = {
            "max_levels": round(st["all"]["max_levels"], 3),
            "L''_max_angle_deg": round(st["light_t_max_angle_deg"], 5),
        }
    # and the same comparison over the built-in scenes (their light is far from +-Y)
    asin = probe(
        renderer,
        PAPER_POLAR,
        "vec4(asin(in0.x), 0.0, 0.0, 0.0)",
        [np.linspace(-1, 1, 200001, dtype=np.float32)[:, None]],
    )[:, 0]
    out["gl_asin_max_abs_err_rad"] = float(
        np.abs(asin - np.arcsin(np.linspace(-1, 1, 200001, dtype=np.float32).astype(np.float64))).max()
    )
    return out


def _summary_4(r):
    e = r["+Y eps 0.0001"]
    return (
        f"L within 1e-4 of +Y, max abs error of L'': polar {fmt(e[PAPER_POLAR]['max_err'])} "
        f"({fmt(e[PAPER_POLAR]['err_over_eps'], 1)} x the 1e-4 horizontal part), {STABLE_POLAR} {fmt(e[STABLE_POLAR]['max_err'])}; "
        f"docs/method.md's L = (1e-4, 1, 0), N = +Z: L''.x = {fmt(r[EXAMPLE][PAPER_POLAR][0])} (polar) vs "
        f"{fmt(r[EXAMPLE][STABLE_POLAR][0])} ({STABLE_POLAR}, exact {fmt(r['example_exact'][0])}); "
        f"llvmpipe asin error up to {fmt(r['gl_asin_max_abs_err_rad'])} rad. Frame with that light: L'' angle "
        f"error {fmt(r['render_light_1e-4_from_Y'][PAPER_POLAR][ANGLE], 4)} vs "
        f"{fmt(r['render_light_1e-4_from_Y'][STABLE_POLAR][ANGLE], 5)} deg, "
        f"{fmt(r['render_light_1e-4_from_Y'][PAPER_POLAR]['max_levels'], 3)} vs "
        f"{fmt(r['render_light_1e-4_from_Y'][STABLE_POLAR]['max_levels'], 3)} levels"
    )


CASE = Case(
    key="4",
    title="L or H within 1e-4 of +-Y in float32",
    naive=(
        "asin(y) is ill-conditioned at |y| ~ 1: float32 rounds 1 - 5e-9 to 1 "
        "and cos(asin(y)) loses the whole horizontal part; Mesa's asin is itself a 4e-4 rad approximation"
    ),
    ours=(
        f"{STABLE_POLAR} (and {SAFE_POLAR}/-twist): cos(alpha) = length(v.xz) and the rotation applied to x, y, z directly; "
        "polar keeps the paper's asin form for comparison"
    ),
    measure=case4_near_y,
    summary=_summary_4,
)
