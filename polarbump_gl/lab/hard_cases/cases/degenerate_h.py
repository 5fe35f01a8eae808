"""Hard case 6: Degenerate H: L = -V."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.geometry.polar_frame import polar_axis, twist_in_chart
from polarbump_gl.lab.hard_cases.case import H_LEN, Case, fmt
from polarbump_gl.lab.hard_cases.measure import ALL_METHODS, levels, unit
from polarbump_gl.lab.hard_cases.probe import probe
from polarbump_gl.lab.hard_cases.scenes import make_scene
from polarbump_gl.lab.method_roles import BASELINE, PAPER_POLAR, SAFE_POLAR, STABLE_POLAR, TWIST_POLAR
from polarbump_gl.reference import frame as reference


def case6_degenerate_h(renderer) -> dict:
    """L = -V: H = normalize(L + V) is undefined; no NaN and no specular."""
    rng = np.random.default_rng(6)
    k = 256
    n = unit(rng.normal(size=(k, 3)))
    l = unit(n + 0.6 * rng.normal(size=(k, 3)))
    l = np.where(np.sum(n * l, 1, keepdims=True) > 0, l, -l)  # lit side: the gate is open
    nm = unit(np.column_stack([rng.normal(0, 0.5, (k, 2)), np.ones(k)]))  # bumped map normals
    tangent = np.column_stack([unit(np.cross(n, [0.3, 1.0, 0.2])), np.ones(k)])
    ax = polar_axis(primitives.uv_sphere(1.0, 16, 8))  # any mesh: polar-safe and -twist need axes
    twists = np.hstack([twist_in_chart(n, tangent, ax.rotation), twist_in_chart(n, tangent, ax.rotation2)])
    spaces = {
        BASELINE: ("probe_space(in0.xyz, in2)", tangent),
        TWIST_POLAR: ("probe_space(in0.xyz, in2, 1.0)", twists),
    }
    out = {"probe": {}}
    for m in ALL_METHODS:
        space, third = spaces.get(m, ("probe_space(in0.xyz)", l))
        helper = (
            f"vec4 degenerate_h(vec4 in0, vec4 in1, vec4 in2, vec4 in3) {{\n"
            f"    vec3 l = in1.xyz, h = halfway(l, -l), l_t, h_t;  // V = -L\n"
            f"    light_to_tangent({space}, l, h, l_t, h_t);  // what scene.frag calls\n"
            f"    return vec4(length(h_t), pow(max(dot(in3.xyz, h_t), 0.0), 40.0), 0.0, 0.0);\n}}"
        )
        res = probe(
            renderer,
            m,
            "degenerate_h(in0, in1, in2, in3)",
            [n, l, third, nm],
            {"u_polar_rotation": ax.rotation, "u_polar_rotation2": ax.rotation2},
            helper,
        )
        out["probe"][m] = {
            "finite": bool(np.isfinite(res).all()),
            "max_len_h''": float(np.nanmax(res[:, 0])),
            "max_specular": float(np.nanmax(res[:, 1])),
        }
    # a frame: the plane seen from behind, the light straight through it along the centre ray
    quad = primitives.plane(2.0, 8, uv_repeat=(2.0, 2.0))
    eye = np.array([0.0, 0.0, -3.2])
    sc = make_scene(quad, eye, -eye, name="L = -V")  # L = -V at the centre pixel; its back is lit
    size = (161, 121)  # odd: a pixel centre on the centre ray
    out["frame"] = {}
    for m in ALL_METHODS:
        gl = renderer.render(sc, m, size, "bilinear")
        ref = reference.render(renderer, sc, m, size)
        c = (size[1] // 2, size[0] // 2)
        out["frame"][m] = {
            "finite": bool(np.isfinite(gl.color).all()),
            "centre_gl_minus_ref_levels": round(levels(np.abs(gl.color[c] - ref.color[c]).max()), 3),
        }
    return out


def _summary_6(r):
    p, f = r["probe"], r["frame"]
    return (
        f"probe, L = -V on the lit side: finite for all; specular tbn {fmt(p[BASELINE]['max_specular'])}, {STABLE_POLAR}/-safe/-twist "
        f"{fmt(max(p[m]['max_specular'] for m in (STABLE_POLAR, SAFE_POLAR, TWIST_POLAR)))}, polar "
        f"{fmt(p[PAPER_POLAR]['max_specular'])} (its H'' of a zero H has length {fmt(p[PAPER_POLAR][H_LEN])}). "
        f"Frame (plane from behind, L = -V at the centre pixel): centre pixel GL vs reference polar "
        f"{fmt(f[PAPER_POLAR]['centre_gl_minus_ref_levels'], 0)} levels, tbn {fmt(f[BASELINE]['centre_gl_minus_ref_levels'])}, "
        f"{STABLE_POLAR}/-safe/-twist {fmt(max(f[m]['centre_gl_minus_ref_levels'] for m in (STABLE_POLAR, SAFE_POLAR, TWIST_POLAR)))}"
    )


CASE = Case(
    key="6",
    title="Degenerate H: L = -V",
    naive=(
        "L + V = 0: normalize(0) is undefined (NaN on some drivers); eq. 5 of a zero "
        "vector returns a unit vector (asin(0) = 0, atan(0, 0) arbitrary)"
    ),
    ours=(
        "halfway() returns 0 for |L + V|^2 <= 1e-12; "
        "scene.frag asks no method to rotate a zero H (h_t = 0 there), so pow(0, n) = 0 and the reference mirrors it"
    ),
    measure=case6_degenerate_h,
    summary=_summary_6,
)
