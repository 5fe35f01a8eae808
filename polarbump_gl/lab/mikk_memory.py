"""Where MikkTSpace's memory goes: each step of scene/mikktspace.corner_tangents on an n x n
cell grid (the scaling meshes, lab/scaling/cases.grid), in bytes per face by tracemalloc:

    python -m polarbump_gl.lab.mikk_memory 700      # about 1M triangles

prints, per step, what was live when it started, its peak and what it left, then the whole
call's peak and what the CornerTangents it returns hold (they stay cached with the mesh).
"""

from __future__ import annotations

import functools
import sys
import tracemalloc

from polarbump_gl.lab.scaling.cases import grid
from polarbump_gl.scene import mikktspace
from polarbump_gl.scene.mesh import Mesh

STEPS = (
    "weld_ids",
    "_same_position_free",
    "face_derivatives",
    "neighbours",
    "corner_groups",
    "_corner_contribution",
    "_accumulate",
)


def measure(n: int) -> list[str]:
    pos, nrm, uv, idx = grid(n)
    mesh = Mesh(pos, nrm, uv, idx)
    faces = len(mesh.indices)
    mesh_bytes = sum(a.nbytes for a in (mesh.positions, mesh.normals, mesh.uvs, mesh.indices))
    lines = [f"{faces} faces; the mesh's arrays {mesh_bytes / faces:.0f} B/face (float64, int64 indices)"]
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    real = {name: getattr(mikktspace, name) for name in STEPS}
    peaks: list[int] = []

    def wrap(name: str):
        @functools.wraps(real[name])
        def timed(*args, **kwargs):
            before, peak = tracemalloc.get_traced_memory()
            peaks.append(peak)  # the peak so far, kept: reset to see this step's own
            tracemalloc.reset_peak()
            out = real[name](*args, **kwargs)
            after, inside = tracemalloc.get_traced_memory()
            peaks.append(inside)
            lines.append(
                f"{name:22s} live before {(before - base) / faces:4.0f}, peak {(inside - base) / faces:4.0f}, "
                f"live after {(after - base) / faces:4.0f} B/face"
            )
            return out

        return timed

    try:
        for name in STEPS:
            setattr(mikktspace, name, wrap(name))
        ct = mikktspace.corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    finally:
        for name, fn in real.items():
            setattr(mikktspace, name, fn)
    held, last = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    whole = max([*peaks, last]) - base
    out_bytes = sum(a.nbytes for a in (ct.tangent, ct.w, ct.defined, ct.frame))
    lines.append(f"corner_tangents peak {whole / faces:.0f} B/face; it returns {out_bytes / faces:.0f} B/face")
    return lines


if __name__ == "__main__":
    print("\n".join(measure(int(sys.argv[1]) if len(sys.argv) > 1 else 700)))
