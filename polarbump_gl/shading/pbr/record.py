"""The record of pbr: glTF 2.0 metallic-roughness, the default for glTF materials."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.methods.record import TextureInput
from polarbump_gl.scene.material import Material
from polarbump_gl.shading.pbr import kernels
from polarbump_gl.shading.record import ShadingKernels, ShadingModel

# material field -> (its uniform, its #define, the define that moves it onto the normal map's uv)
MAPS = {
    "metallic_roughness_map": ("u_metallic_roughness_map", "HAS_METALLIC_ROUGHNESS_MAP", "METALLIC_ROUGHNESS_ON_UV"),
    "occlusion_map": ("u_occlusion_map", "HAS_OCCLUSION_MAP", "OCCLUSION_ON_UV"),
    "emissive_map": ("u_emissive_map", "HAS_EMISSIVE_MAP", "EMISSIVE_ON_UV"),
}


def uniforms(material: Material, filter: str) -> dict:
    values: dict = {
        "u_metallic": material.metallic,
        "u_roughness": material.roughness,
        "u_emissive": tuple(material.emissive),
        "u_occlusion_strength": material.occlusion_strength,
    }
    for field_name, (uniform, _, _) in MAPS.items():
        texels = getattr(material, field_name)
        if texels is not None:
            values[uniform] = TextureInput(texels, filter, material.pbr_wrap.get(field_name, ("repeat", "repeat")))
    return values


def flags(material: Material) -> tuple[str, ...]:
    out: list[str] = []
    for field_name, (_, has, on_uv) in MAPS.items():
        if getattr(material, field_name) is not None:
            out.append(has)
            if material.pbr_uv.get(field_name, "base") == "uv":
                out.append(on_uv)
    return tuple(out)


def reads_uv(material: Material) -> bool:
    return any(getattr(material, f) is not None for f in MAPS)


MODEL = ShadingModel(
    "pbr",
    "SHADING_PBR",
    Path(__file__).with_name("pbr.glsl"),
    "glTF 2.0 metallic-roughness (Appendix B: Lambert, GGX, height-correlated Smith, Schlick)",
    ShadingKernels(kernels.shading_inputs, kernels.ambient_term, kernels.direct_term, kernels.finish_shading),
    uniforms,
    flags,
    tuple(d for has, on in ((h, o) for _, h, o in MAPS.values()) for d in (has, on)),
    reads_uv,
    order=20,
)
