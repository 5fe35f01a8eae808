"""Hard case 8: Degenerate UVs for tbn."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.geometry.tangents import compute_tangents, uv_orientation
from polarbump_gl.lab.hard_cases.case import Case, fmt
from polarbump_gl.lab.hard_cases.measure import SIZE, stats_levels
from polarbump_gl.lab.hard_cases.scenes import make_scene
from polarbump_gl.lab.method_roles import BASELINE, TWIST_POLAR
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.mesh import Mesh


def case8_degenerate_uvs(renderer) -> dict:
    """Zero-area and collinear UV triangles, mirrored UVs, a seam: tbn's tangents stay a frame."""
    quad = primitives.plane(2.0, 4, uv_repeat=(2.0, 2.0))
    zero = quad.uvs.copy()
    zero[quad.indices[5]] = zero[quad.indices[5][0]]  # one triangle's three corners share a UV
    meshes = {
        "zero-area UV triangle": Mesh(quad.positions, quad.normals, zero, quad.indices),
        "all UVs collinear": Mesh(
            quad.positions, quad.normals, np.column_stack([quad.uvs[:, 0], quad.uvs[:, 0]]), quad.indices
        ),
        "all UVs equal": Mesh(quad.positions, quad.normals, np.zeros_like(quad.uvs), quad.indices),
        "mirrored islands": builtin_scene("mirrored").mesh,
        "UV sphere seam + poles": primitives.uv_sphere(1.0, 32, 16, uv_repeat=(2.0, 1.0)),
    }
    out = {}
    for label, mesh in meshes.items():
        t = compute_tangents(mesh)
        sc = make_scene(mesh, (0.3, 0.4, 3.4), (0.35, 0.45, 1.0), name=label)
        gl = renderer.render(sc, BASELINE, SIZE, "bilinear")
        ref = reference.render(renderer, sc, BASELINE, SIZE)
        out[label] = {
            "finite": bool(np.isfinite(t).all()),
            "max_len_err": float(np.abs(np.linalg.norm(t[:, :3], axis=1) - 1).max()),
            "max_T.N": float(np.abs(np.sum(t[:, :3] * mesh.normals, 1)).max()),
            "w_values": sorted({float(x) for x in t[:, 3]}),
            "gl_finite": bool(np.isfinite(gl.color).all()),
            "impl_max_levels": stats_levels(gl, ref)["max"],
        }
    # the mirror seam: the two islands share position, normal and UV there; MikkTSpace groups a
    # vertex's corners by UV orientation too, so each island keeps its own handedness
    mesh = meshes["mirrored islands"]
    t = compute_tangents(mesh)
    sc = builtin_scene("mirrored")
    ref_tbn = reference.render(renderer, sc, BASELINE, SIZE)
    twist = renderer.render(sc, TWIST_POLAR, SIZE, "bilinear")
    out["mirror seam weld"] = {
        "vertices_with_other_islands_w": int(np.sum(t[:, 3] != uv_orientation(mesh))),
        "polar_twist_vs_tbn_split_weld_max_levels": stats_levels(twist, ref_tbn)["max"],
    }
    return out


def _summary_8(r):
    meshes = [k for k in r if k != "mirror seam weld"]
    ok = all(r[k]["finite"] and r[k]["max_len_err"] < 1e-9 and r[k]["max_T.N"] < 1e-9 for k in meshes)
    w = r["mirror seam weld"]
    return (
        f"{', '.join(meshes)}: finite, unit, orthogonal: {'yes' if ok else 'NO'} (max |len-1| "
        f"{fmt(max(r[k]['max_len_err'] for k in meshes))}, max |T.N| {fmt(max(r[k]['max_T.N'] for k in meshes))}); "
        f"GL tbn vs reference <= {fmt(max(r[k]['impl_max_levels'] for k in meshes), 3)} levels. Mirror seam: "
        f"{w['vertices_with_other_islands_w']} vertices get the other island's w (corners are grouped by "
        f"UV orientation); {TWIST_POLAR} vs reference tbn there {fmt(w['polar_twist_vs_tbn_split_weld_max_levels'], 3)} levels"
    )


CASE = Case(
    key="8",
    title="Degenerate UVs for tbn",
    naive=(
        "zero-area or collinear UV triangles give 0/0 tangents; mirrored islands flip "
        "handedness; a seam's duplicated vertices get one-sided tangents"
    ),
    ours=(
        "MikkTSpace's rules (scene/mikktspace.py): a face with no UV area joins its neighbours' group; a group whose "
        "sum is zero -> the world axis least aligned with N; w from the UV orientation; corners are grouped only "
        "across shared edges with equal position, normal and UV and the same orientation, so a seam's sides keep "
        "their own tangents and a mirror's islands their own w (the vertex is split)"
    ),
    measure=case8_degenerate_uvs,
    summary=_summary_8,
)
