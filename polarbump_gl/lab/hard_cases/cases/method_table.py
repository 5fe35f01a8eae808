"""The per-scene figures of the polar variants, and where polar-safe's singular points land."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin.scenes import SMALL_SCENES, builtin_scene
from polarbump_gl.geometry.polar_frame import polar_axis
from polarbump_gl.lab.hard_cases.case import Case
from polarbump_gl.lab.hard_cases.measure import SIZE, measure_scene
from polarbump_gl.lab.method_roles import SAFE_POLAR, STABLE_POLAR, TWIST_POLAR
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.scene import Scene


def axis_report(scene: Scene, renderer=None, size=SIZE) -> dict:
    """Where polar-safe's singular points land: the axis, and visible pixels near +-A."""
    ax = polar_axis(scene.mesh)
    out = {
        "axis": [round(float(x), 4) for x in ax.axis],
        "min_angle_to_vertex_normal_deg": round(ax.min_angle_deg, 3),
        "axis2": [round(float(x), 4) for x in ax.axis2],
    }
    if renderer is not None:
        s = reference.visible_surface(renderer, scene, size)
        ang = np.degrees(np.arccos(np.clip(np.abs(s.normal @ ax.axis), 0, 1)))
        out["visible_pixels_within_2deg_of_axis"] = int(np.sum(ang < 2.0))
        out["closest_visible_normal_deg"] = round(float(ang.min()), 2)
    return out


def method_table(renderer, methods=(STABLE_POLAR, SAFE_POLAR, TWIST_POLAR), scene_names=None) -> dict:
    """{scene: {method: {implementation, method}}} at 160x120, GL bilinear: the figures the
    regression bounds (tests/goldens/method_bounds.json) are set from."""
    out = {}
    for name in scene_names or list(SMALL_SCENES):
        sc = builtin_scene(name)
        out[name] = measure_scene(renderer, sc, methods)
        out[name]["axis"] = axis_report(sc, renderer)
    return out


CASE = Case(
    key="methods",
    title="",
    naive="",
    ours="",
    measure=method_table,
    summary=None,  # its own table in docs/hard_cases.md (doc.methods_markdown)
)
