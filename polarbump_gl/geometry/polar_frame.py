"""Where the polar frame's singular axis goes (polar-safe), and the per-vertex twist that turns
the polar frame into the UV tangent frame (polar-twist).

The paper's frame is latitude/longitude around world +Y: singular where N = +-Y. polar-safe
turns the whole frame by a per-mesh rotation R (the uniform u_polar_rotation) that takes a
chosen axis A to +Y, so the singularity sits at N = +-A instead. A is the direction least
aligned with any vertex normal: over candidate axes a, maximise min_i angle(a, +-n_i), i.e.
minimise max_i |a . n_i|. The search tries world +Y first (so a mesh that leaves +Y clear
keeps the paper's frame exactly), then 2048 directions on a Fibonacci sphere, then refines
the best by a shrinking ring search. Ties keep the earliest candidate, so the choice is
deterministic. The normals searched are the distinct directions (an O(n log n) hash sort); a
mesh with more than EXACT_LIMIT of them (a scan) is searched on one direction per cell of a
1/GRID lattice (O(n), no sort), and the answer is then polished exactly on the normals that
can be nearest within _POLISH of it, so the search costs the same for 50k or 5M vertices. It depends on the mesh only, never on the camera, so the frame does not
move when the view does and the per-vertex twist can be precomputed.

What it buys: no vertex sits at (or within `min_angle` of) the singularity, so per-vertex
quantities are defined everywhere, and a mesh with a normal-free direction (an open mesh: a
plane, a terrain, a dome) has no singularity on its surface at all. What it cannot buy: on
a closed surface the interpolated normals take every direction (and, by the hairy-ball
theorem, no tangent field on a sphere is continuous everywhere), so the singular point
still lies inside some triangle, with its antipode on the far side; it is merely put where
the vertex normals are sparsest. See docs/hard_cases.md for where it lands on each scene.

polar-twist therefore uses two charts: A and a second axis A2 perpendicular to it (the
direction on that great circle least aligned with any normal). Each vertex stores the twist
of its UV tangent in both charts; each fragment uses the chart whose axis is farther from
its N. Since (N.A)^2 + (N.A2)^2 <= 1, the chosen axis is always at least 45 degrees away, so
no fragment evaluates a polar frame near its singularity. Both charts turned by their own
twist give the same UV frame, so the switch between them is invisible (it moves a pixel by
the twist's interpolation error only, measured in docs/hard_cases.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from polarbump_gl.equal_rows import row_groups
from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.vectors import polar_sincos

CANDIDATES = 2048
_PAPER_AXIS = np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True)
class PolarAxis:
    axis: np.ndarray  # unit A: the frame is singular where N = +-A
    rotation: np.ndarray  # 3x3 R, R @ A = +Y: world -> chart
    min_angle_deg: float  # min over vertices of angle(A, +-n): how far the nearest normal is
    axis2: np.ndarray  # polar-twist's second chart: A2 perpendicular to A
    rotation2: np.ndarray  # R2 @ A2 = +Y


def fibonacci_sphere(n: int) -> np.ndarray:
    """(n, 3) nearly uniform unit directions (the golden-angle spiral)."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = i * np.pi * (3.0 - np.sqrt(5.0))
    return np.column_stack([r * np.cos(phi), z, r * np.sin(phi)])


def max_abs_dot(axes: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """(K,) max_i |axes[k] . normals[i]|: the cosine of the angle to the nearest +-normal.
    Chunked so that no temporary holds more than about 4 million products."""
    out = np.empty(len(axes))
    chunk = max(1, (1 << 22) // max(len(normals), 1))
    for s in range(0, len(axes), chunk):
        out[s : s + chunk] = np.abs(axes[s : s + chunk] @ normals.T).max(axis=1)
    return out


@dataclass(frozen=True)
class _Directions:
    """The normals as the search reads them: `search` is every distinct direction up to sign
    (exact) or, on a mesh with more than EXACT_LIMIT of them, one per cell of a 1/GRID
    lattice; `full` (then) holds them all, for the exact polish of the coarse answer."""

    search: np.ndarray
    full: np.ndarray | None = None


EXACT_LIMIT = 32768  # distinct directions searched exactly (every mesh in the tests, the default scene)
GRID = 64  # the coarse lattice: a direction moves to its cell's by at most sqrt(3)/2/GRID rad (0.78 deg)
_POLISH = 3.0 * np.sqrt(3.0) / 2.0 / GRID  # how far the exact polish may move the coarse answer, rad


def _canonical(normals: np.ndarray) -> np.ndarray:
    n = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    n = np.where((n[:, 1:2] < 0) | ((n[:, 1:2] == 0) & (n[:, 0:1] < 0)), -n, n)  # |a.n| ignores sign
    return n + 0.0  # -0.0 -> 0.0, so equal directions have equal bits


def _directions(normals: np.ndarray) -> _Directions:
    n = _canonical(normals)
    if len(n) <= 8 * EXACT_LIMIT:
        exact = n[np.sort(row_groups(n.view(np.int64))[1])]
        if len(exact) <= EXACT_LIMIT:
            return _Directions(exact)
    side = 2 * GRID + 1  # each coordinate of the lattice point is one of -GRID .. GRID
    cell = np.rint(n * GRID).astype(np.int64) + GRID
    used = np.zeros(side**3, bool)
    used[(cell[:, 0] * side + cell[:, 1]) * side + cell[:, 2]] = True  # O(n): no sort
    k = np.flatnonzero(used)
    pts = np.column_stack([k // (side * side), (k // side) % side, k % side]).astype(np.float64) - GRID
    return _Directions(pts / np.linalg.norm(pts, axis=1, keepdims=True), n)


def _perpendiculars(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.eye(3)[np.argmin(np.abs(a))]
    u = np.cross(a, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u)


def _band(full: np.ndarray, a: np.ndarray, radius: float) -> np.ndarray:
    """The normals that can be the nearest to some axis within `radius` of a: |a'.n| and |a.n|
    differ by at most |a' - a| <= radius, so one with |a.n| below max - 2 radius never is."""
    d = np.abs(full @ a)
    return full[d >= d.max() - 2.0 * radius]


def _ring_refine(best, best_score, n, step, ring, origin=None, radius=np.inf):
    """Shrinking ring search about `best`; trials farther than `radius` from `origin` are skipped."""
    for _ in range(40):
        if step < 1e-7:
            break
        u, v = _perpendiculars(best)
        trial = best * np.cos(step) + np.sin(step) * (np.outer(np.cos(ring), u) + np.outer(np.sin(ring), v))
        m = n
        if origin is not None:
            trial = trial[trial @ origin >= np.cos(radius)]
            m = _band(n, best, step)  # trials lie within `step` of best: only these can be nearest
        s = max_abs_dot(trial, m) if len(trial) else np.zeros(0)
        j = int(np.argmin(s)) if len(s) else -1
        if j >= 0 and s[j] < best_score - 1e-15:
            best, best_score = trial[j] / np.linalg.norm(trial[j]), s[j]
        else:
            step *= 0.5
    return best, best_score


def choose_axis(normals: np.ndarray, candidates: int = CANDIDATES, dirs: _Directions | None = None):
    """(unit axis, cos of its angle to the nearest +-normal); see the module docstring. On a
    mesh with more than EXACT_LIMIT distinct normals the search runs on the coarse lattice, then
    an exact polish within _POLISH of its answer (on the band of normals that can matter there),
    and the returned cosine is exact over every normal."""
    dirs = _directions(normals) if dirs is None else dirs
    n = dirs.search
    first = [_PAPER_AXIS]
    mean = normals.mean(axis=0)
    if np.linalg.norm(mean) > 0.9:  # normals clustered about m: the axis nearest +Y that is
        m = mean / np.linalg.norm(mean)  # perpendicular to m keeps the frame nearest the paper's
        p = _PAPER_AXIS - m * m[1]
        if np.linalg.norm(p) > 1e-6:
            first.append(p / np.linalg.norm(p))
    cands = np.vstack(first + [fibonacci_sphere(candidates)])
    score = max_abs_dot(cands, n)
    k = int(np.argmin(score))  # first minimum: +Y wins a tie
    ring = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    step = np.sqrt(4.0 * np.pi / candidates)  # the Fibonacci spacing, radians
    best, best_score = _ring_refine(cands[k], score[k], n, step, ring)
    if dirs.full is not None:
        band = _band(dirs.full, best, _POLISH)
        origin = best
        best, best_score = _ring_refine(
            best, max_abs_dot(best[None], band)[0], band, _POLISH / 2, ring, origin, _POLISH
        )
    if best[1] < 0:  # +-A give the same singular set; keep the one nearer +Y so R is a small turn
        best = -best
    return best, float(best_score)


def _theta_refine(best, best_score, n, u, v, step, lo=-np.inf, hi=np.inf):
    while step > 1e-8:
        trial = np.array([t for t in (best - step, best + step) if lo <= t <= hi])
        m = n if np.isinf(lo) else _band(n, np.cos(best) * u + np.sin(best) * v, step)  # as in _ring_refine
        s = max_abs_dot(np.outer(np.cos(trial), u) + np.outer(np.sin(trial), v), m) if len(trial) else trial
        j = int(np.argmin(s)) if len(s) else -1
        if j >= 0 and s[j] < best_score - 1e-15:
            best, best_score = trial[j], s[j]
        else:
            step *= 0.5
    return best


def second_axis(normals: np.ndarray, a: np.ndarray, samples: int = 720, dirs: _Directions | None = None):
    """The direction perpendicular to `a` least aligned with any +-normal (ring search; coarse,
    then polished exactly, on a mesh with many distinct normals, as in choose_axis)."""
    dirs = _directions(normals) if dirs is None else dirs
    n = dirs.search
    u, v = _perpendiculars(a)
    theta = np.linspace(0.0, np.pi, samples, endpoint=False)  # +-A2 are the same chart pole
    score = max_abs_dot(np.outer(np.cos(theta), u) + np.outer(np.sin(theta), v), n)
    k = int(np.argmin(score))
    best = _theta_refine(theta[k], score[k], n, u, v, np.pi / samples)
    if dirs.full is not None:
        a2 = np.cos(best) * u + np.sin(best) * v
        band = _band(dirs.full, a2, _POLISH)  # a turn by dt moves a2 by |dt|
        s0 = max_abs_dot(a2[None], band)[0]
        best = _theta_refine(best, s0, band, u, v, _POLISH / 2, best - _POLISH, best + _POLISH)
    a2 = np.cos(best) * u + np.sin(best) * v
    return -a2 if a2[1] < 0 else a2


def rotation_to_y(a: np.ndarray) -> np.ndarray:
    """The smallest rotation R with R @ a = +Y (Rodrigues); a = -Y turns half a circle about X."""
    a = np.asarray(a, dtype=np.float64) / np.linalg.norm(a)
    c = float(a[1])
    if c < -1.0 + 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    k = np.cross(a, _PAPER_AXIS)  # rotation axis, |k| = sin(angle)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + kx + kx @ kx / (1.0 + c)


def polar_axis(mesh: Mesh) -> PolarAxis:
    """The mesh's axes, computed once per Mesh (Mesh.derived)."""
    return mesh.derived("polar_axis", _polar_axis)


def _polar_axis(mesh: Mesh) -> PolarAxis:
    dirs = _directions(mesh.normals)  # once for both searches
    axis, cos_min = choose_axis(mesh.normals, dirs=dirs)
    axis2 = second_axis(mesh.normals, axis, dirs=dirs)
    return PolarAxis(
        axis, rotation_to_y(axis), float(np.degrees(np.arccos(min(cos_min, 1.0)))), axis2, rotation_to_y(axis2)
    )


def polar_axes_of(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """T and B of the polar frame at unit normals n (chart space), as polar_stable_pars.glsl
    implies them: T = (cos b, 0, -sin b), B = (-sin a sin b, cos a, -sin a cos b)."""
    sa, cos_a, sb, cb = polar_sincos(n).T
    t = np.column_stack([cb, np.zeros_like(cb), -sb])
    b = np.column_stack([-sa * sb, cos_a, -sa * cb])
    return t, b


def twist_in_chart(normals: np.ndarray, tangents: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """(V, 2) (cos gamma, sin gamma): gamma turns the chart's polar T about N onto the tangent."""
    n = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    t_p, b_p = polar_axes_of(n @ rotation.T)
    t = tangents[:, :3] @ rotation.T
    c, s = np.sum(t * t_p, axis=1), np.sum(t * b_p, axis=1)
    length = np.hypot(c, s)
    ok = length > 1e-12  # only where the tangent is parallel to N: no twist is defined
    return np.column_stack(
        [np.where(ok, c / np.where(ok, length, 1.0), 1.0), np.where(ok, s / np.where(ok, length, 1.0), 0.0)]
    )


def vertex_twist(mesh: Mesh) -> np.ndarray:
    """(V, 4) (cos g1, sin g1, cos g2, sin g2): the UV tangent's (tangents_for) twist about N
    from the polar frame of each chart. The angle is stored as its cosine and sine so that
    the rasteriser interpolates a 2-vector: gamma = pi - e at one corner and -pi + e at the
    next are neighbours as vectors, while an interpolated angle would sweep the long way
    round through 0. The handedness w travels beside it (vertex_handedness).
    """
    ax, tan = polar_axis(mesh), tangents_for(mesh)
    return np.hstack([twist_in_chart(mesh.normals, tan, ax.rotation), twist_in_chart(mesh.normals, tan, ax.rotation2)])


def vertex_handedness(mesh: Mesh) -> np.ndarray:
    """(V, 1) w = +-1 of the UV tangent frame, B = w cross(N, T); -1 on mirrored islands."""
    return tangents_for(mesh)[:, 3:4]


MIRROR_SCALE = 3.0  # polar_world_pars.glsl: the length of the stored twist is w's code


def packed_twist(mesh: Mesh) -> np.ndarray:
    """(V, 2) polar-world's per-vertex data: (cos g, sin g) of the UV tangent's twist from the
    polar frame of chart A (polar_frame.twist_in_chart), of length 1 where w = +1 and
    MIRROR_SCALE where w = -1 (mirrored UV islands): the handedness costs no extra float."""
    tan = tangents_for(mesh)
    cs = twist_in_chart(mesh.normals, tan, polar_axis(mesh).rotation)
    return np.where(tan[:, 3:4] < 0.0, MIRROR_SCALE, 1.0) * cs
