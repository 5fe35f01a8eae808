"""Hard case twist-wrap: Twist gamma near +-pi at the corners of one triangle."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.geometry.polar_frame import vertex_twist
from polarbump_gl.gl.renderer import Frame
from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import SIZE, stats_levels
from polarbump_gl.lab.hard_cases.scenes import make_scene
from polarbump_gl.lab.method_roles import BASELINE, TWIST_POLAR
from polarbump_gl.methods.registry import get_method
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.mesh import Mesh


def twist_wrap(renderer) -> dict:
    """gamma at the corners alternates between pi - e and -pi + e (a UV layout turned half a
    circle against the polar frame): interpolating the angle sweeps through 0, interpolating
    (cos, sin) does not."""
    quad = primitives.plane(2.0, 8, uv_repeat=(2.0, 2.0))
    k = np.arange(len(quad.positions))
    delta = np.where(k % 2 == 0, 0.03, -0.03)  # corners at pi +- 0.03
    tangent = np.column_stack([np.cos(np.pi + delta), np.sin(np.pi + delta), np.zeros(len(k)), np.ones(len(k))])
    mesh = Mesh(quad.positions, quad.normals, quad.uvs, quad.indices, tangent, "twist-wrap")
    sc = make_scene(mesh, (0.5, -0.4, 3.2), (0.35, 0.45, 1.0), name="twist-wrap")
    tw = vertex_twist(mesh)
    gamma = np.degrees(np.arctan2(tw[:, 1], tw[:, 0]))
    ref_tbn = reference.render(renderer, sc, BASELINE, SIZE)
    gl = renderer.render(sc, TWIST_POLAR, SIZE, "bilinear")
    # the same frame with gamma interpolated as an angle (what a float twist attribute would do)
    s = reference.visible_surface(renderer, sc, SIZE, ("tangent", "twist", "handedness"))
    g = np.arctan2(tw[:, 1], tw[:, 0])
    g_pix = np.einsum("pk,pk->p", s.bary, g[mesh.indices[s.triangle]])
    as_angle = dict(s.attributes)
    as_angle["twist"] = np.column_stack([np.cos(g_pix), np.sin(g_pix), np.cos(g_pix), np.sin(g_pix)])
    from dataclasses import replace

    color, _ = reference.fragment(get_method(TWIST_POLAR), sc, replace(s, attributes=as_angle))
    angle_frame = Frame(s.image(color, 0.0), s.mask, None, 0.0)
    return {
        "corner_gamma_deg": [round(float(gamma.min()), 2), round(float(gamma.max()), 2)],
        "vector_interpolation_vs_tbn": stats_levels(gl, ref_tbn),
        "angle_interpolation_vs_tbn": stats_levels(angle_frame, ref_tbn),
    }


def _summary_twist(r):
    return (
        f"corner twists {r['corner_gamma_deg'][0]} / {r['corner_gamma_deg'][1]} deg: (cos, sin) interpolation vs tbn max "
        f"{fmt(r['vector_interpolation_vs_tbn']['max'], 3)} levels; the angle interpolated instead: max "
        f"{fmt(r['angle_interpolation_vs_tbn']['max'], 0)} levels"
    )


CASE = Case(
    key="twist-wrap",
    title="Twist gamma near +-pi at the corners of one triangle",
    naive="an interpolated angle goes from pi - e through 0 to -pi + e",
    ours="(cos gamma, sin gamma) interpolated as a 2-vector and renormalised: neighbours stay neighbours",
    measure=twist_wrap,
    summary=_summary_twist,
)
