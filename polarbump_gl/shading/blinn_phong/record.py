"""The record of blinn-phong: the paper's model, the built-in scenes' and OBJ/PLY/STL's default."""

from __future__ import annotations

from pathlib import Path

from polarbump_gl.scene.material import Material
from polarbump_gl.shading.blinn_phong import kernels
from polarbump_gl.shading.record import ShadingKernels, ShadingModel


def uniforms(material: Material, filter: str) -> dict:
    return {"u_kd": material.kd, "u_ks": material.ks, "u_shininess": material.shininess}


MODEL = ShadingModel(
    "blinn-phong",
    "SHADING_BLINN_PHONG",
    Path(__file__).with_name("blinn_phong.glsl"),
    "the paper's Blinn-Phong: I_a C + sum I_i (k_d C N.L + k_s (N.H)^n)",
    ShadingKernels(kernels.shading_inputs, kernels.ambient_term, kernels.direct_term, kernels.finish_shading),
    uniforms,
    order=10,
)
