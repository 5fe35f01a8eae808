"""Hard case 2: z = 0 and z < 0 for N and L."""

from __future__ import annotations

import numpy as np

from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import exact_polar, rotation_matrix, unit
from polarbump_gl.lab.hard_cases.probe import probe_to_tangent
from polarbump_gl.lab.method_roles import PAPER_POLAR, STABLE_POLAR
from polarbump_gl.methods import shared_kernels as shading


def case2_quadrants(renderer) -> dict:
    """atan2 quadrants, z = 0 and z < 0 for N and L, against the rotation matrix; atan(x/z)."""
    rng = np.random.default_rng(2)
    base = unit(rng.normal(size=(4000, 3)))
    special = unit(
        np.array(
            [
                [1, 0.3, 0],
                [-1, 0.3, 0],
                [1, 0.2, -1e-7],
                [0.5, 0.5, -0.7],
                [-0.5, -0.5, -0.7],
                [0.3, 0.8, -0.0],
                [-0.6, 0.1, 0.0],
            ],
            float,
        )
    )
    n = np.vstack([base, special, base[:7]]).astype(np.float32)
    v = np.vstack([base[::-1], base[:7], special]).astype(np.float32)
    want = exact_polar(n, v)
    out = {
        "z_negative_N": int(np.sum(n[:, 2] < 0)),
        "z_zero_N": int(np.sum(n[:, 2] == 0)),
        "z_negative_L": int(np.sum(v[:, 2] < 0)),
        "z_zero_L": int(np.sum(v[:, 2] == 0)),
    }
    for m in (PAPER_POLAR, STABLE_POLAR):
        out[m] = {"gl_max_err": float(np.abs(probe_to_tangent(renderer, m, n, v) - want).max())}
    n64, v64 = unit(n.astype(np.float64)), unit(v.astype(np.float64))
    want = np.einsum("pij,pj->pi", rotation_matrix(n64), v64)  # float64 throughout from here
    out["numpy_atan2_max_err"] = float(np.abs(shading.polar_to_tangent(v64, shading.polar_angles(n64)) - want).max())
    with np.errstate(divide="ignore", invalid="ignore"):

        def naive_angles(x):  # the paper as printed: beta = atan(x / z)
            return np.stack([np.arcsin(np.clip(x[:, 1], -1, 1)), np.arctan(x[:, 0] / x[:, 2])], -1)

        an, av = naive_angles(n64), naive_angles(v64)
        d = av[:, 1] - an[:, 1]
        ca, sa, can, san = np.cos(av[:, 0]), np.sin(av[:, 0]), np.cos(an[:, 0]), np.sin(an[:, 0])
        naive = np.stack([ca * np.sin(d), sa * can - np.cos(d) * ca * san, sa * san + np.cos(d) * ca * can], -1)
        err = np.abs(naive - want).max(axis=1)
        nan_at_origin = bool(np.isnan(np.arctan(np.float64(0.0) / np.float64(0.0))))
    # atan(x/z) is off by pi for z < 0; eq. 5 sees only d = beta_L - beta_N, so the result is
    # wrong exactly when one of N, L has z < 0 and the other not
    wrong = err > 1e-6
    nonzero = (n64[:, 2] != 0) & (v64[:, 2] != 0)
    differ = nonzero & (np.sign(n64[:, 2]) != np.sign(v64[:, 2]))
    agree = nonzero & ~differ
    out["naive_atan"] = {
        "wrong_fraction": round(float(np.mean(wrong)), 4),
        "max_err": float(np.nanmax(err)),
        "wrong_when_z_signs_differ": round(float(np.mean(wrong[differ])), 4),
        "wrong_when_z_signs_agree": round(float(np.mean(wrong[agree])), 4),
        "nan_for_x_eq_z_eq_0": nan_at_origin,
    }
    return out


def _summary_2(r):
    n = r["naive_atan"]
    return (
        f"GL vs rotation matrix, all quadrants incl. z = +-0: polar {fmt(r[PAPER_POLAR]['gl_max_err'])}, "
        f"{STABLE_POLAR} {fmt(r[STABLE_POLAR]['gl_max_err'])} (max abs in L''); NumPy atan2 "
        f"{fmt(r['numpy_atan2_max_err'])}. atan(x/z): wrong for {fmt(100 * n['wrong_when_z_signs_differ'], 0)} % of "
        f"pairs whose z signs differ ({fmt(100 * n['wrong_when_z_signs_agree'], 0)} % when they agree), error up to "
        f"{fmt(n['max_err'])} (L'' reversed); NaN at x = z = 0"
    )


CASE = Case(
    key="2",
    title="z = 0 and z < 0 for N and L",
    naive="the printed atan(x / z) loses the back hemisphere (off by pi) and divides by zero",
    ours=f"atan2 in GLSL and NumPy; {STABLE_POLAR} needs no angle at all (sin/cos of beta are x, z over their length)",
    measure=case2_quadrants,
    summary=_summary_2,
)
