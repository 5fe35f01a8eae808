"""Hard case 3: beta_L - beta_N crossing +-pi."""

from __future__ import annotations

import numpy as np

from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import exact_polar
from polarbump_gl.lab.hard_cases.probe import probe_to_tangent
from polarbump_gl.lab.method_roles import PAPER_POLAR, STABLE_POLAR
from polarbump_gl.methods import shared_kernels as shading
from polarbump_gl.methods.polar_vertex.kernels import polar_angles_to_tangent


def case3_wrap(renderer) -> dict:
    """beta_L - beta_N crossing +-pi: sin/cos of the wrapped difference equal the unwrapped."""
    rng = np.random.default_rng(3)
    k = 2000
    alpha_n, alpha_l = rng.uniform(-1.2, 1.2, k), rng.uniform(-1.2, 1.2, k)
    off_n, off_l = rng.uniform(0.0, 0.3, k), rng.uniform(0.0, 0.3, k)

    def vec(a, b):
        return np.column_stack([np.cos(a) * np.sin(b), np.sin(a), np.cos(a) * np.cos(b)])

    # crossing: beta_N just below +pi, beta_L just above -pi, so d = beta_L - beta_N ~ -2 pi;
    # control: the same pair turned by pi about Y, so d is small and nothing wraps
    sets = {
        "crossing": (vec(alpha_n, np.pi - off_n), vec(alpha_l, -np.pi + off_l)),
        "control": (vec(alpha_n, -off_n), vec(alpha_l, off_l)),
    }
    out = {}
    for label, (n, v) in sets.items():
        n32, v32 = n.astype(np.float32), v.astype(np.float32)
        want = exact_polar(n32, v32)
        out[label] = {
            m: float(np.abs(probe_to_tangent(renderer, m, n32, v32) - want).max()) for m in (PAPER_POLAR, STABLE_POLAR)
        }
    n, v = sets["crossing"]
    an, av = shading.polar_angles(n), shading.polar_angles(v)
    d = av[:, 1] - an[:, 1]
    out["d_range"] = [round(float(d.min()), 3), round(float(d.max()), 3)]
    unwrapped = av.copy()
    unwrapped[:, 1] = av[:, 1] + 2 * np.pi  # beta_L taken on the other branch: d in (-0.6, 0)
    out["numpy_wrapped_vs_unwrapped"] = float(
        np.abs(shading.polar_to_tangent(v, an) - polar_angles_to_tangent(unwrapped, an)).max()
    )
    return out


def _summary_3(r):
    return (
        f"d in [{r['d_range'][0]}, {r['d_range'][1]}]: GL max error crossing / control pairs: polar "
        f"{fmt(r['crossing'][PAPER_POLAR])} / {fmt(r['control'][PAPER_POLAR])}, {STABLE_POLAR} {fmt(r['crossing'][STABLE_POLAR])} / "
        f"{fmt(r['control'][STABLE_POLAR])}; float64 wrapped vs unwrapped {fmt(r['numpy_wrapped_vs_unwrapped'])}"
    )


CASE = Case(
    key="3",
    title="beta_L - beta_N crossing +-pi",
    naive="a difference near -2pi or 2pi could be thought to need unwrapping",
    ours=f"none needed: eq. 5 uses only sin(d), cos(d), which are 2pi-periodic; {STABLE_POLAR} forms no difference",
    measure=case3_wrap,
    summary=_summary_3,
)
