"""What the hard cases measure with: exact float64 rotations, frame rows, jumps and twists, and
the GL-against-reference figures of a scene (filter "bilinear", as compare.py does).
"Levels" are linear intensity x 255."""

from __future__ import annotations

import numpy as np

from polarbump_gl.gl.renderer import Frame
from polarbump_gl.methods.registry import tagged
from polarbump_gl.metrics import ERROR_BASELINE, error_stats, measure_methods
from polarbump_gl.reference import frame as reference
from polarbump_gl.reference import kernels
from polarbump_gl.scene.scene import Scene

SIZE = (160, 120)
# The methods the hard cases study, by their records' tags (methods/record.py TAGS): the polar
# methods in tangent space with per-fragment trig (neither table nor per-vertex angles), and
# the error baseline they are measured against.
POLAR_FAMILY = tuple(
    m.name for m in tagged("tangent-space", "polar-family") if not (m.has("table") or m.has("vertex-lit"))
)
ALL_METHODS = (ERROR_BASELINE,) + POLAR_FAMILY


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def rotation_matrix(n):
    """(P, 3, 3) R = Rx(alpha_N) Ry(beta_N) in float64 from a unit N: R N = +Z (docs/method.md)."""
    a = np.arcsin(np.clip(n[:, 1], -1, 1))
    b = np.arctan2(n[:, 0], n[:, 2])
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    z, o = np.zeros_like(a), np.ones_like(a)
    ry = np.stack([np.stack([cb, z, -sb], -1), np.stack([z, o, z], -1), np.stack([sb, z, cb], -1)], -2)
    rx = np.stack([np.stack([o, z, z], -1), np.stack([z, ca, -sa], -1), np.stack([z, sa, ca], -1)], -2)
    return rx @ ry


def exact_polar(n, v):
    """float64 v'' = R v of the paper's rotation, from the float32 inputs as given."""
    n64 = unit(np.asarray(n, np.float32).astype(np.float64))
    return np.einsum("pij,pj->pi", rotation_matrix(n64), np.asarray(v, np.float32).astype(np.float64))


def levels(x) -> float:
    return float(x) * 255.0


def rounded_levels(st: dict) -> dict:
    """The hard cases' figures from metrics.error_stats: max, p99.9 and mean levels, rounded."""
    a = st["all"]
    return {"max": round(a["max_levels"], 3), "p99_9": round(a["p99_9_levels"], 3), "mean": round(a["mean_levels"], 4)}


def stats_levels(gl: Frame, ref: Frame) -> dict:
    return rounded_levels(error_stats(gl, ref))


def frame_rows(method: str, scene: Scene, s: reference.Surface) -> np.ndarray:
    """(P, 3, 3) the method's tangent frame per pixel, rows T, B, N in world space (float64
    reference): to_tangent is linear, so to_tangent(e_j) is column j of [T; B; N]."""
    ts = kernels.tangent_space(method, s, scene)
    cols = [kernels.to_tangent(method, ts, np.broadcast_to(e, s.normal.shape)) for e in np.eye(3)]
    return np.stack(cols, axis=-1)


def frame_jump_deg(s: reference.Surface, rows: np.ndarray, same_surface_deg: float = 5.0) -> float:
    """Largest angle between the frame T of horizontally or vertically adjacent pixels whose
    normals differ by less than `same_surface_deg` (so a silhouette is not counted): a
    continuous frame moves by about the surface's own turn per pixel, a singular one by up
    to 180 degrees."""
    t = s.image(rows[:, 0, :], np.nan)
    n = s.image(s.normal, np.nan)
    worst = 0.0
    for a, b, na, nb in ((t[:, 1:], t[:, :-1], n[:, 1:], n[:, :-1]), (t[1:], t[:-1], n[1:], n[:-1])):
        ok = np.isfinite(a[..., 0]) & np.isfinite(b[..., 0])
        ok &= np.sum(np.where(ok[..., None], na * nb, 0), -1) > np.cos(np.radians(same_surface_deg))
        cos = np.clip(np.sum(a[ok] * b[ok], -1), -1, 1)
        if cos.size:
            worst = max(worst, float(np.degrees(np.arccos(cos.min()))))
    return worst


def twist_deg(rows: np.ndarray, rows_ref: np.ndarray) -> np.ndarray:
    """(P,) signed angle about N from the reference frame's T to this frame's T."""
    t, t_ref, b_ref = rows[:, 0], rows_ref[:, 0], rows_ref[:, 1]
    return np.degrees(np.arctan2(np.sum(t * b_ref, -1), np.sum(t * t_ref, -1)))


def measure_scene(renderer, scene: Scene, methods=ALL_METHODS, size=SIZE) -> dict:
    """{method: {"implementation": levels, "method": levels vs reference tbn, "finite": bool}}."""
    out = {}
    for p in measure_methods(renderer, scene, methods, size):
        out[p.method.name] = {
            "implementation": rounded_levels(p.implementation),
            "method": rounded_levels(p.error),
            "finite": bool(np.isfinite(p.gl.color).all()),
        }
    return out
