"""Tangent basis: a file's TANGENT per corner against MikkTSpace (the project's exact
generator, scene/mikktspace.py): the largest angle, where it is, and the corners whose
handedness w disagrees, mirrored islands apart."""

from __future__ import annotations

import numpy as np

from polarbump_gl.check.islands import face_uv_areas
from polarbump_gl.check.report import Finding
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.mikktspace import CornerTangents

# The file's tangents of the bundled Khronos models match ours to 0.003 degrees (README); an
# exporter's float16/8-bit tangent packing and a different weld tolerance stay within a few
# degrees. Past 10 degrees the map is lit in another frame than the one it was baked in.
ANGLE_WARN_DEG = 10.0
# Past that on this share of the corners the map is lit in another frame over a visible part of the
# model (BoomBox: 75.5 %, a tangent turned: 100 %): an error. Fewer is an exporter's own weld or
# averaging at a few vertices (Khronos' FlightHelmet: 0.2 to 3.1 %, 99 % of corners within 15
# degrees), where seams may show: a warning.
ANGLE_ERROR_SHARE = 0.05
# Handedness w off MikkTSpace on faces covering this share of the material's UV area or more draws
# the map's green upside down over a visible part (w forced to +1 on NormalTangentMirrorTest: 42.8 %):
# an error. Less is a few faces an exporter signed otherwise (Khronos' FlightHelmet, RubberWoodMat:
# 9 faces, 0.04 % of its UV area): a warning.
W_ERROR_AREA = 0.01
FIX_TANGENTS = (
    "re-export the mesh with MikkTSpace tangents (Blender glTF exporter: Tangents on), or drop its TANGENT "
    "attribute so engines generate MikkTSpace"
)


def corner_differences(mesh: Mesh, ct: CornerTangents) -> tuple[np.ndarray, np.ndarray]:
    """(F, 3) angle in degrees between the file's tangent (made orthogonal to N, as the shader
    uses it) and MikkTSpace's, and (F, 3) where the handedness differs; both only where
    MikkTSpace has a frame."""
    assert mesh.tangents is not None
    ft = mesh.tangents[mesh.indices]  # (F, 3, 4)
    n = mesh.normals[mesh.indices]
    t = ft[..., :3] - n * np.sum(n * ft[..., :3], axis=-1, keepdims=True)  # as the shader uses it
    t /= np.maximum(np.linalg.norm(t, axis=-1, keepdims=True), 1e-30)
    cos = np.clip(np.sum(t * ct.tangent, axis=-1), -1.0, 1.0)
    angle = np.degrees(np.arccos(cos))
    ok = ct.defined
    angle = np.where(ok, angle, 0.0)
    w_file = np.where(ft[..., 3] < 0, -1.0, 1.0)
    return angle, ok & (w_file != ct.w)


def compare(mesh: Mesh, ct: CornerTangents, mirrored_face: np.ndarray, material: str) -> tuple[dict, list]:
    """(figures, findings) of mesh.tangents (the file's) against the MikkTSpace corners ct, over
    the corners where MikkTSpace has a frame."""
    angle, w_off = corner_differences(mesh, ct)
    ok = ct.defined
    worst = np.unravel_index(int(np.argmax(angle)), angle.shape)
    where = mesh.positions[mesh.indices[worst]].tolist()
    mirrored = np.broadcast_to(mirrored_face[:, None], w_off.shape)
    figures = {
        "corners": int(ok.sum()),
        "largest_angle_deg": round(float(angle.max()), 4),
        "worst_face": int(worst[0]),
        "worst_corner": int(worst[1]),
        "handedness_off": int(w_off.sum()),
        "handedness_off_mirrored": int((w_off & mirrored).sum()),
    }
    out = []
    if float(angle.max()) > ANGLE_WARN_DEG:
        share = float(np.mean(angle[ok] > ANGLE_WARN_DEG)) if ok.any() else 0.0
        out.append(
            Finding(
                "tangent-basis",
                "error" if share >= ANGLE_ERROR_SHARE else "warning",
                material,
                f"the file's TANGENT is up to {angle.max():.1f} degrees off MikkTSpace ({100 * share:.1f} % of corners "
                f"past {ANGLE_WARN_DEG:g}), worst at face {worst[0]} corner {worst[1]} "
                f"({', '.join(f'{x:.3g}' for x in where)})",
                {k: figures[k] for k in ("largest_angle_deg", "worst_face", "worst_corner")} | {"share_off": share},
                FIX_TANGENTS,
            )
        )
    if w_off.any():
        in_mirror = int((w_off & mirrored).sum())
        check = "mirrored-w" if in_mirror * 2 >= int(w_off.sum()) else "tangent-basis"
        area = face_uv_areas(mesh)
        area_off = float(area[w_off.any(axis=1)].sum() / area.sum()) if area.sum() > 0 else 1.0
        out.append(
            Finding(
                check,
                "error" if area_off >= W_ERROR_AREA else "warning",
                material,
                f"handedness w disagrees with MikkTSpace on {int(w_off.sum())} of {int(ok.sum())} corners "
                f"({in_mirror} on mirrored islands; their faces {100 * area_off:.2f} % of the UV area): the "
                "bitangent there points along -v, the map's green is read upside down",
                {"handedness_off": int(w_off.sum()), "handedness_off_mirrored": in_mirror, "area_share_off": area_off},
                "export w = -1 on mirrored UV islands (MikkTSpace): " + FIX_TANGENTS,
            )
        )
    return figures, out
