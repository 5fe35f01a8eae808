"""What a mesh file brings before its images are decoded, and the one check every loaded mesh
passes whatever parsed it (trimesh, our glTF reader, or a faster parser swapped in)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.scene.mesh import Mesh

# Coordinates beyond this overflow float32 once projected (the GPU computes in float32).
MAX_COORDINATE = 1e18
# A mesh smaller than this across loses its shape on the GPU: measured on llvmpipe, a quad 1e-30
# across renders the pixels it does 1 across, one 1e-34 across does not (float32 flushes subnormals).
MIN_EXTENT = 1e-30


@dataclass
class MaterialSource:
    """One material as the file describes it, before its images are decoded."""

    name: str = "material"
    normal_map: object = None  # a Path, a PIL image (embedded in a glTF), or None
    normal_scale: float = 1.0  # glTF normalTexture.scale (scales the map's xy)
    height_map: Path | None = None  # MTL map_Bump / bump
    bump_multiplier: float = 1.0  # MTL -bm
    base_color_map: object = None  # sRGB-encoded; a Path or a PIL image
    base_color: tuple | None = None  # linear RGB (glTF baseColorFactor)
    kd: float | None = None
    ks: float | None = None
    shininess: float | None = None
    double_sided: bool = False
    bump_kind: str = "auto"  # what height_map holds: auto (sniffed), height or normal
    alpha_cutoff: float | None = None  # glTF alphaMode MASK: discard below it; None: opaque
    alpha: float = 1.0  # glTF baseColorFactor's alpha
    alpha_map: object = None  # MASK: the base-colour image (a PIL image) whose alpha is read
    normal_wrap: tuple[str, str] = ("repeat", "repeat")  # glTF sampler wrapS, wrapT (Material)
    base_wrap: tuple[str, str] = ("repeat", "repeat")
    pbr: dict | None = None  # glTF metallic-roughness, occlusion, emissive (formats/gltf/pbr.py)


@dataclass
class MeshFile:
    """What a mesh file brought: the mesh (face_materials numbers `materials`), and them."""

    mesh: Mesh
    materials: list[MaterialSource] = field(default_factory=lambda: [MaterialSource()])
    flat_faces: int = 0  # OBJ without vn: triangles in no smoothing group, shaded flat
    lights: tuple = ()  # glTF KHR_lights_punctual (scene/light.PunctualLight), world space


def checked(mf: MeshFile, path) -> MeshFile:
    """The mesh arrays, already consistent (Mesh validates counts, indices and NaN on
    construction), checked for what would leave nothing to frame: every vertex at one point,
    or coordinates the GPU's float32 cannot project."""
    pos = mf.mesh.positions
    big = float(np.abs(pos).max())
    if big > MAX_COORDINATE:
        raise InputError(
            path, f"a vertex coordinate is {big:.3g}; the limit is {MAX_COORDINATE:g} (float32 on the GPU)"
        )
    lo, hi = mf.mesh.bounds
    span = float((hi - lo).max())
    if span <= 1e-12 * max(big, 1e-300):  # no camera distance can be told apart from the point
        raise InputError(
            path, f"all {len(pos)} vertices are at one point ({', '.join(f'{x:g}' for x in lo)}): nothing to draw"
        )
    if span < MIN_EXTENT:
        raise InputError(
            path,
            f"the mesh is {span:.3g} across; the limit is {MIN_EXTENT:g} (float32 on the GPU loses smaller shapes)",
        )
    for i, m in enumerate(mf.materials):
        if m.base_color is not None and not np.isfinite(m.base_color).all():
            raise InputError(path, f"material {i} ({m.name}): base colour {m.base_color} is not finite")
    return mf
