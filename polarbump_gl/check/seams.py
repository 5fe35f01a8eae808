"""The seam test: each UV seam's two sides shaded in the asset's own frame, lit from several
directions, with the float64 reference's shading steps (mirror/shading.py: the map sampled as
GL_LINEAR reads it, the TBN frame as tbn_pars.glsl builds it). A map baked in the tangent basis
the mesh is drawn with shades both sides of a seam alike; a foreign basis shows a jump there.
The largest jump is given in 8-bit levels (diffuse intensity x 255)."""

from __future__ import annotations

import numpy as np

from polarbump_gl.check.islands import _EDGES, Layout
from polarbump_gl.check.report import Finding
from polarbump_gl.methods.shared_kernels import tbn_frame
from polarbump_gl.reference.shading import sample_normal
from polarbump_gl.scene.mesh import Mesh

STEPS = np.array([0.25, 0.5, 0.75])  # points along each seam edge, off its ends (corners bleed)
TILT = 1.0  # lights at 45 degrees off the surface normal, towards +-T and +-B, and one along N
# Per-seam mean jump over its points and lights, 90th percentile over seams. A two-island plane baked
# in its MikkTSpace frames measured 0.81 levels, with one island's frame turned 90 degrees 103
# (tests/test_check.py); 8 is well above the first. An info note only (docs/check.md: creases).
SEAM_WARN_LEVELS = 8.0
# The shaded normal one and two texels inside a face differ by more than 5 degrees: a crease of the
# high-poly surface runs along the seam (the Barrel's hoops), and the jump there is the crease's.
CREASE_COS = float(np.cos(np.radians(5.0)))
SMOOTH_COS = float(np.cos(np.radians(1.0)))  # the two sides' vertex normals within 1 degree: a smooth seam


def _side(mesh: Mesh, tangents: np.ndarray, face, edge, flip, normal_map, wrap, inset: float = 0.0):
    """Shaded normals (S, P, 3), TBN frames and interpolated normals at the seam points of one
    side, `inset` texels inside the face."""
    i = np.array([e[0] for e in _EDGES])[edge]
    j = np.array([e[1] for e in _EDGES])[edge]
    s = np.where(flip[:, None], 1.0 - STEPS[None, :], STEPS[None, :])[..., None]  # (S, P, 1)
    ca, cb = mesh.indices[face, i], mesh.indices[face, j]
    cc = mesh.indices[face, 3 - i - j]
    mid = (mesh.uvs[ca] + mesh.uvs[cb]) / 2
    far = np.linalg.norm((mesh.uvs[cc] - mid) * np.array(normal_map.shape[1::-1]), axis=-1)
    d = np.minimum(inset / np.maximum(far, 1e-9), 0.3)[:, None, None]

    def lerp(a):
        return (a[ca][:, None] * (1 - s) + a[cb][:, None] * s) * (1 - d) + a[cc][:, None] * d

    n = lerp(mesh.normals)
    n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-30)
    t4 = tangents[face]  # (S, 3 corners, 4)
    ta = np.take_along_axis(t4, i[:, None, None], 1)[:, 0]
    tb = np.take_along_axis(t4, j[:, None, None], 1)[:, 0]
    tc = np.take_along_axis(t4, (3 - i - j)[:, None, None], 1)[:, 0]
    tan = (ta[:, None] * (1 - s) + tb[:, None] * s) * (1 - d) + tc[:, None] * d
    tan[..., 3] = np.where(ta[:, None, 3] < 0, -1.0, 1.0)
    tbn = tbn_frame(n, tan)
    n_map = sample_normal(normal_map, lerp(mesh.uvs), wrap)
    shaded = np.einsum("...ij,...j->...i", tbn, n_map)
    return shaded / np.maximum(np.linalg.norm(shaded, axis=-1, keepdims=True), 1e-30), tbn, n


def _edge_side(mesh: Mesh, tangents, face, edge, flip, normal_map, wrap):
    """One side's shaded normals on the seam, extrapolated from one and two texels inside its face
    (2 f(1) - f(2)): the texels on an island's border are half its neighbour's, or padding, under
    GL_LINEAR; read inside, the two sides would sit at different points of a detailed map."""
    a, _, _ = _side(mesh, tangents, face, edge, flip, normal_map, wrap, 1.0)
    b, _, _ = _side(mesh, tangents, face, edge, flip, normal_map, wrap, 2.0)
    _, tbn, n = _side(mesh, tangents, face, edge, flip, normal_map, wrap, 0.0)
    e = 2.0 * a - b
    steady = np.sum(a * b, axis=-1) > CREASE_COS  # no crease of the baked surface at the seam
    return e / np.maximum(np.linalg.norm(e, axis=-1, keepdims=True), 1e-30), tbn, n, steady


def seam_jumps(mesh: Mesh, lay: Layout, corner_tangents4: np.ndarray, normal_map, wrap) -> np.ndarray:
    """(S, 3) per smooth seam: the mean over its points and lights of |I1 - I2| x 255, the max,
    and the seam's row in lay.seams."""
    if len(lay.seams) == 0:
        return np.zeros((0, 3))
    f1, k1, f2, k2 = lay.seams.T
    none = np.zeros(len(f1), bool)
    n1, tbn1, g, steady1 = _edge_side(mesh, corner_tangents4, f1, k1, none, normal_map, wrap)
    n2, _, g2, steady2 = _edge_side(mesh, corner_tangents4, f2, k2, lay.seam_flip, normal_map, wrap)
    # a hard edge jumps whatever the map; so does a seam on a crease of the baked surface
    smooth = np.all((np.sum(g * g2, axis=-1) > SMOOTH_COS) & steady1 & steady2, axis=1)
    t, b = tbn1[..., 0], np.cross(g, tbn1[..., 0])
    lights = [g] + [g + TILT * d for d in (t, -t, b, -b)]
    jumps = []
    for light in lights:
        light = light / np.maximum(np.linalg.norm(light, axis=-1, keepdims=True), 1e-30)
        i1 = np.maximum(np.sum(n1 * light, axis=-1), 0.0)
        i2 = np.maximum(np.sum(n2 * light, axis=-1), 0.0)
        jumps.append(np.abs(i1 - i2) * 255.0)
    j = np.stack(jumps, axis=-1)[smooth]  # (S, P, L)
    return np.column_stack([j.mean(axis=(1, 2)), j.max(axis=(1, 2)), np.flatnonzero(smooth)])


def check_seams(jumps: np.ndarray, mesh: Mesh, lay: Layout, material: str, tangents: str) -> tuple[dict, list]:
    if len(jumps) == 0:
        return {"seams": 0}, []
    p90 = float(np.percentile(jumps[:, 0], 90))
    worst = int(np.argmax(jumps[:, 1]))
    f = int(lay.seams[int(jumps[worst, 2]), 0])
    figures = {
        "seams": len(jumps),
        "p90_mean_jump_levels": round(p90, 3),
        "largest_jump_levels": round(float(jumps[worst, 1]), 3),
        "worst_face": f,
    }
    out = []
    if p90 > SEAM_WARN_LEVELS:
        where = mesh.positions[mesh.indices[f]].mean(axis=0)
        out.append(
            Finding(
                "seams",
                "info",  # not yet validated: a tiling map jumps at every seam (docs/check.md)
                material,
                f"lighting jumps across UV seams with {tangents}: 90 % of {len(jumps)} seam edges under {p90:.1f} levels, "
                f"the largest {jumps[worst, 1]:.0f} (face {f} at {', '.join(f'{x:.3g}' for x in where)})",
                figures,
                "rebake the map in MikkTSpace (Blender, Substance, Marmoset, xNormal: tangent space MikkTSpace) "
                "with the same mesh, normals and UVs the engine draws",
            )
        )
    return figures, out
