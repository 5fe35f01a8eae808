"""Hard case tangent-turn: supplied tangents that turn by more than 90 degrees within a triangle."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin import primitives as assets
from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import SIZE, stats_levels
from polarbump_gl.lab.hard_cases.scenes import make_scene
from polarbump_gl.methods.registry import tagged
from polarbump_gl.metrics import ERROR_BASELINE
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.mesh import Mesh

TURNS_DEG = (60, 100, 130, 160)
# the polar methods turned onto the UV frame, against the error baseline (record tags)
METHODS = tuple(m.name for m in tagged("uv-frame", "polar-family"))
BASE = ERROR_BASELINE


def turned_plane(turn_deg: float, w: float) -> Mesh:
    """A flat grid (9 x 9 vertices, so every triangle has corners of both parities) whose
    tangents alternate between 0 and turn_deg in the plane: what an asset's supplied tangents
    (an exporter's, a baker's) can do across a UV seam folded into one triangle."""
    quad = assets.plane(2.0, 8, uv_repeat=(2.0, 2.0))
    k = np.arange(len(quad.positions))
    a = np.radians(np.where(k % 2 == 0, 0.0, turn_deg))
    tangent = np.column_stack([np.cos(a), np.sin(a), np.zeros(len(k)), np.full(len(k), w)])
    return Mesh(quad.positions, quad.normals, quad.uvs, quad.indices, tangent, f"turn-{turn_deg:g}")


def tangent_turn(renderer) -> dict:
    """Method error against reference tbn per turn and handedness. tbn interpolates the tangent
    vector and renormalises; the polar methods interpolate (cos, sin) of the twist, so on a
    plane (one polar frame) the direction is the same, and only the length differs: it shrinks
    to cos(turn / 2) midway, and polar-twist/polar-world read w from it (|t|^2 > 2.25 with
    MIRROR_SCALE 3), which a turn past 120 degrees breaks for w = -1."""
    out = {}
    for w in (1.0, -1.0):
        for turn in TURNS_DEG:
            sc = make_scene(turned_plane(turn, w), (0.5, -0.4, 3.2), (0.35, 0.45, 1.0), name="tangent-turn")
            ref = reference.render(renderer, sc, BASE, SIZE)
            row = {BASE: stats_levels(renderer.render(sc, BASE, SIZE, "bilinear"), ref)}
            for m in METHODS:
                row[m] = stats_levels(renderer.render(sc, m, SIZE, "bilinear"), ref)
            out[f"w{int(w):+d} turn {turn}"] = row
    return out


def _summary(r):
    parts = []
    for key, row in r.items():
        worst = max(METHODS, key=lambda m: row[m]["p99_9"])
        parts.append(f"{key}: {worst} p99.9 {fmt(row[worst]['p99_9'], 2)} ({BASE} {fmt(row[BASE]['p99_9'], 2)})")
    return "method error vs tbn, worst polar method per case: " + "; ".join(parts) + " levels"


CASE = Case(
    key="tangent-turn",
    title="Supplied tangents that turn by more than 90 degrees within a triangle",
    naive="interpolated (cos, sin) twist pairs shorten with the turn, and the pair's length carries w",
    ours="the direction is tbn's on a plane; w stays decodable up to a 120 degree turn (|t| >= 0.5 of 3)",
    measure=tangent_turn,
    summary=_summary,
)
