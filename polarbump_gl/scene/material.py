"""Material: a decoded normal map plus the Blinn-Phong constants."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Material:
    """normal_map: (H, W, 3) float32 unit tangent-space normals, row 0 = top of the image,
    or None for a flat surface. base_color is linear RGB; base_color_map, when given,
    replaces it: (H, W, 3) float32 linear RGB, or (H, W, 3) uint8 sRGB-encoded texels, which
    the GPU decodes (an sRGB texture; the reference: formats/maps/decode.base_color_linear).
    double_sided: back faces are shaded with N, T and B flipped (glTF doubleSided);
    otherwise a back face keeps the front's frame (nothing is culled either way).
    alpha_cutoff: glTF alphaMode MASK, a fragment whose alpha (alpha times alpha_map's texel,
    read at the base colour's coordinates) is below it is discarded; None = opaque.
    normal_wrap, base_wrap: each map's (u, v) wrap mode, "repeat" or "clamp" (GL_REPEAT,
    GL_CLAMP_TO_EDGE; a glTF sampler's wrapS, wrapT); the alpha map follows base_wrap.

    The pbr shading model's inputs (glTF 2.0 metallic-roughness; Blinn-Phong ignores them):
    metallic, roughness (factors), metallic_roughness_map ((H, W, 3) float32 linear, B = metallic,
    G = roughness, multiplied by the factors), occlusion_map ((H, W, 1) float32 linear, R) with
    occlusion_strength (ambient only), emissive (linear RGB factor, KHR_materials_emissive_strength
    folded in) and emissive_map ((H, W, 3) float32 linear). pbr_uv names, for each of the three
    maps, the coordinates it reads: "uv" (the normal map's) or "base" (the base colour's)."""

    normal_map: np.ndarray | None = None
    kd: float = 0.8
    ks: float = 0.35
    shininess: float = 40.0
    base_color: tuple[float, float, float] = (0.75, 0.75, 0.75)
    base_color_map: np.ndarray | None = None
    name: str = "material"
    double_sided: bool = False
    alpha_cutoff: float | None = None
    alpha: float = 1.0
    alpha_map: np.ndarray | None = None  # (H, W, 1) float32 linear alpha, row 0 = top
    normal_wrap: tuple[str, str] = ("repeat", "repeat")
    base_wrap: tuple[str, str] = ("repeat", "repeat")
    metallic: float = 0.0
    roughness: float = 0.5
    metallic_roughness_map: np.ndarray | None = None
    occlusion_map: np.ndarray | None = None
    occlusion_strength: float = 1.0
    emissive: tuple[float, float, float] = (0.0, 0.0, 0.0)
    emissive_map: np.ndarray | None = None
    pbr_wrap: dict[str, tuple[str, str]] = field(default_factory=dict)  # map name -> (u, v) wrap; missing: repeat
    pbr_uv: dict[str, str] = field(default_factory=dict)  # map name -> "uv" or "base"; missing: "base"
