"""Regenerate tests/goldens/mikktspace/*.npz: the reference MikkTSpace's per-corner tangents.

    python -m tests.make_mikk_goldens            # every mesh in tests/mikk_meshes.py
    python -m tests.make_mikk_goldens NAME ...   # only those
    python -m tests.make_mikk_goldens --extract-barrel barrel.glb   # re-extract the Barrel's geometry

Needs pymikktspace 0.3.0 (it wraps the unmodified mikktspace.c; CONTRIBUTING.md says how to
build it). The reference is given each corner unindexed (it welds by value itself) and
writes one tangent per corner: xyz and the sign w, float32 as it computes them.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from tests.mikk_meshes import BARREL, GOLDEN_DIR, MESHES, corner_inputs, extract_mesh, inputs_crc


def reference_tangents(mesh) -> np.ndarray:
    """(3F, 4) float32: the reference's tangent and w for every corner of mesh.indices."""
    import mikktspace

    pos, nrm, uv = corner_inputs(mesh)
    out = mikktspace.gen_default(np.arange(len(pos)), pos.ravel(), nrm.ravel(), uv.ravel())
    if out is None:
        raise SystemExit(f"{mesh.name}: the reference failed")
    return np.frombuffer(out, np.float32).reshape(-1, 4)


def main(names: list[str]) -> None:
    GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
    if names[:1] == ["--extract-barrel"]:
        extract_mesh(Path(names[1]), BARREL)
        names = ["third-party-barrel"]
    for name in names or list(MESHES):
        mesh = MESHES[name]()
        tan = reference_tangents(mesh)
        np.savez_compressed(GOLDEN_DIR / f"{name}.npz", tangent=tan, inputs_crc=np.uint32(inputs_crc(mesh)))
        print(f"{name}: {len(mesh.indices)} faces")


if __name__ == "__main__":
    main(sys.argv[1:])
