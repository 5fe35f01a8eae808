"""Error figures: one definition of pixel error, one statistics function (error_stats), one
measured pair (measure_pair: GL X against reference X and against reference tbn), which
compare, the hard cases, the bench and the regression tests all use.

Two kinds of error, reported separately for each method X:
  implementation  GL X against reference X: float32, interpolation and sampling;
  method          GL X against reference tbn: what X's tangent frame costs for a normal map
                  authored in UV tangent space (the ground truth).
Errors are linear intensities clipped to the displayable [0, 1]; "levels" are the same
numbers times 255. Silhouette pixels (covered, with an uncovered neighbour) are reported on
their own.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from polarbump_gl.gl.renderer import Frame, Renderer
from polarbump_gl.methods.record import Method
from polarbump_gl.methods.registry import get_method
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.scene import Scene

TOLERANCE = 2 / 255  # the regression tests' bound, in linear units
# the method error's yardstick: every method against reference tbn (the paper's eq. 1 on the mesh's tangents)
ERROR_BASELINE = "tbn"


def silhouette(mask: np.ndarray) -> np.ndarray:
    """Covered pixels with at least one uncovered 8-neighbour (or on the frame border)."""
    pad = np.pad(mask, 1, constant_values=False)
    h, w = mask.shape
    all_covered = np.ones_like(mask)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            all_covered &= pad[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]
    return mask & ~all_covered


def displayable(color: np.ndarray) -> np.ndarray:
    """Linear colour clipped to [0, 1], float64: the one definition of error every report uses
    (x 255 for levels). Above 1 every 8-bit output saturates, and a float32 rounding of an
    overexposed 1673.44 (fetch's unnormalised H'') is no error anyone sees."""
    return np.clip(np.nan_to_num(np.asarray(color, dtype=np.float64)), 0.0, 1.0)


def pixel_error(a: Frame, b: Frame) -> np.ndarray:
    """(H, W) max-over-channels absolute difference of displayable colour; 0 where uncovered."""
    both = a.mask & b.mask
    out = np.zeros(both.shape)
    out[both] = np.abs(displayable(a.color[both]) - displayable(b.color[both])).max(axis=1)  # covered rows only
    return out


def angular_error_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between row vectors, degrees: atan2(|a x b|, a.b), accurate near 0 where acos is not."""
    a, b = np.nan_to_num(np.asarray(a, dtype=np.float64)), np.nan_to_num(np.asarray(b, dtype=np.float64))
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1)))


def error_stats(gl: Frame, ref: Frame, tolerance: float = TOLERANCE) -> dict:
    """Figures over covered pixels; `interior` leaves the silhouette out. `over_tolerance`
    counts the pixels whose error exceeds `tolerance` (linear units)."""
    if not (gl.mask == ref.mask).all():
        raise AssertionError("GL and reference coverage differ; the visibility buffer is broken")
    err = pixel_error(gl, ref)
    edge = silhouette(gl.mask)
    out: dict[str, object] = {"covered_pixels": int(gl.mask.sum()), "silhouette_pixels": int(edge.sum())}
    for label, sel in (("all", gl.mask), ("interior", gl.mask & ~edge), ("silhouette", edge)):
        e = err[sel]
        if e.size == 0:
            continue
        mse = float(np.mean(e**2))
        p99_9, p99 = float(np.quantile(e, 0.999)), float(np.quantile(e, 0.99))
        out[label] = {
            "max": float(e.max()),
            "mean": float(e.mean()),
            "p99_9": p99_9,
            "p99": p99,
            "max_levels": float(e.max() * 255),
            "mean_levels": float(e.mean() * 255),
            "p99_9_levels": p99_9 * 255,
            "p99_levels": p99 * 255,
            "psnr_db": float(10 * np.log10(1.0 / mse)) if mse > 0 else float("inf"),
            "over_tolerance": int(np.sum(e > tolerance)),
            "fraction_within_tolerance": float(np.mean(e <= tolerance)),
        }
    if gl.light_t is not None and ref.light_t is not None:
        ang = angular_error_deg(gl.light_t[gl.mask].astype(np.float64), ref.light_t[gl.mask])
        out["light_t_max_angle_deg"] = float(np.nanmax(ang)) if ang.size else 0.0
        out["light_t_mean_angle_deg"] = float(np.nanmean(ang)) if ang.size else 0.0
        out["light_t_p99_angle_deg"] = float(np.nanpercentile(ang, 99)) if ang.size else 0.0
    return out


def shade_frame(scene: Scene, method: Method, surface: reference.Surface) -> Frame:
    """reference.render's frame from a visible surface already at hand (one visibility pass
    for several methods: the surface must carry `method`'s attributes). `seconds` is the
    shading time alone."""
    start = time.perf_counter()
    color, l_t = reference.shade(method, scene, surface)
    return Frame(surface.image(color, 0.0), surface.mask, surface.image(l_t, 0.0), time.perf_counter() - start)


@dataclass
class Pair:
    """The measured pair of one method X on one scene: GL X against reference X
    (implementation error) and against reference tbn (method error)."""

    method: Method
    gl: Frame
    ref: Frame | None  # reference X; None where X has no NumPy mirror (see `note`)
    ref_tbn: Frame
    implementation: dict | None  # error_stats(gl, ref)
    error: dict  # error_stats(gl, ref_tbn): the method error
    note: str = ""


def measure_pair(
    renderer: Renderer,
    scene: Scene,
    method: Method | str,
    size,
    ref_tbn: Frame | None = None,
    tolerance: float = TOLERANCE,
    mirror_required: bool = True,
    surface: reference.Surface | None = None,
    gl_filter: str = "bilinear",
) -> Pair:
    """GL X (filter "bilinear", which the reference emulates exactly; L'' written too) against
    reference X and reference tbn (pass `ref_tbn` to share one over several methods, and a
    `surface` with X's attributes to shade reference X on it). With `mirror_required` False a
    method the reference cannot shade gets implementation None. Another `gl_filter` renders the GL
    side so (compare --filter): the reference still samples bilinear, and the figures include the
    difference."""
    m = get_method(method) if isinstance(method, str) else method
    if ref_tbn is None:
        ref_tbn = reference.render(renderer, scene, ERROR_BASELINE, size)
    gl = renderer.render(scene, m, size, gl_filter, write_light_t=True)
    ref: Frame | None = ref_tbn
    note = ""
    if m.name != "tbn":
        try:
            ref = reference.render(renderer, scene, m, size) if surface is None else shade_frame(scene, m, surface)
        except ValueError as err:  # no NumPy mirror for this method
            if mirror_required:
                raise
            ref, note = None, str(err)
    impl = error_stats(gl, ref, tolerance) if ref is not None else None
    return Pair(m, gl, ref, ref_tbn, impl, error_stats(gl, ref_tbn, tolerance), note)


def measure_methods(
    renderer: Renderer, scene: Scene, methods: Iterable[Method | str], size, **kwargs
) -> Iterator[Pair]:
    """measure_pair for each method in turn, over one visibility pass and one reference tbn
    frame. A generator, so a caller that keeps only the figures holds one method's frames at a
    time."""
    records = [get_method(m) if isinstance(m, str) else m for m in methods]
    tbn = get_method("tbn")
    names = tuple(dict.fromkeys(a for m in [*records, tbn] for a in m.attributes))
    surface = reference.visible_surface(renderer, scene, size, names)
    ref_tbn = shade_frame(scene, tbn, surface)
    for m in records:
        yield measure_pair(renderer, scene, m, size, ref_tbn, surface=surface, **kwargs)


def compare_scene(renderer: Renderer, scene: Scene, methods, size, gl_filter="bilinear") -> tuple[dict, dict]:
    """({method: {"implementation": stats, "method": stats}}, {key: (gl, ref) frames})."""
    results, frames = {}, {}
    for p in measure_methods(renderer, scene, methods, size, gl_filter=gl_filter):
        name = p.method.name
        results[name] = {
            "implementation": p.implementation,
            "method": p.error,
            "reference_seconds": p.ref.seconds if p.ref is not None else None,
        }
        frames[(name, "implementation")] = (p.gl, p.ref)
        frames[(name, "method")] = (p.gl, p.ref_tbn)
    return results, frames
