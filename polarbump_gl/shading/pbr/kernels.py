"""float64 mirror of pbr.glsl, function by function with the same names (arrays (P, 3) for
vec3, (P,) for float). Read the GLSL for the formulas and their sources."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.vectors import dot

MIN_ROUGHNESS = 0.045


def _map_uv(material: Any, name: str, uv: np.ndarray, base_uv: np.ndarray) -> np.ndarray:
    return uv if material.pbr_uv.get(name, "base") == "uv" else base_uv


def shading_inputs(material: Any, uv: np.ndarray, base_uv: np.ndarray, base: np.ndarray, texture: Any) -> dict:
    """texture(texels, uv, wrap): the reference's GL_LINEAR sampler (reference/shading.py)."""

    def _sample(material: Any, name: str, uv: np.ndarray, base_uv: np.ndarray) -> np.ndarray:
        texels = getattr(material, name).astype(np.float64)
        wrap = material.pbr_wrap.get(name, ("repeat", "repeat"))
        return texture(texels, _map_uv(material, name, uv, base_uv), wrap)

    p = len(uv)
    metallic = np.full(p, float(material.metallic))
    roughness = np.full(p, float(material.roughness))
    if material.metallic_roughness_map is not None:
        mr = _sample(material, "metallic_roughness_map", uv, base_uv)
        roughness = roughness * mr[:, 1]
        metallic = metallic * mr[:, 2]
    ao = np.ones(p)
    if material.occlusion_map is not None:
        ao = 1.0 + material.occlusion_strength * (_sample(material, "occlusion_map", uv, base_uv)[:, 0] - 1.0)
    emissive = np.broadcast_to(np.asarray(material.emissive, dtype=np.float64), (p, 3))
    if material.emissive_map is not None:
        emissive = emissive * _sample(material, "emissive_map", uv, base_uv)[:, :3]
    roughness = np.clip(roughness, MIN_ROUGHNESS, 1.0)
    base = np.broadcast_to(np.asarray(base, dtype=np.float64), (p, 3))
    metallic = np.clip(metallic, 0.0, 1.0)
    return {"base": base, "metallic": metallic, "alpha": roughness * roughness, "ao": ao, "emissive": emissive}


def ambient_term(m: dict, ambient: float) -> np.ndarray:
    return ambient * m["ao"][:, None] * m["base"]


def distribution_ggx(n_h: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    a2 = alpha * alpha
    d = n_h * n_h * (a2 - 1.0) + 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(n_h > 0.0, a2 / (np.pi * d * d), 0.0)


def visibility_smith(n_l, n_v, h_l, h_v, alpha) -> np.ndarray:
    a2 = alpha * alpha
    gl = n_l + np.sqrt(a2 + (1.0 - a2) * n_l * n_l)
    gv = n_v + np.sqrt(a2 + (1.0 - a2) * n_v * n_v)
    return np.where((h_l > 0.0) & (h_v > 0.0), 1.0 / (gl * gv), 0.0)


def fresnel_schlick(f0: np.ndarray, v_h: np.ndarray) -> np.ndarray:
    k = 1.0 - np.abs(v_h)
    return f0 + (1.0 - f0) * (k**5)[:, None]


def direct_term(n, l, h, v, m: dict, radiance: np.ndarray) -> np.ndarray:
    n, l, h, v = (np.broadcast_to(x, m["base"].shape) for x in (n, l, h, v))
    n_l = np.maximum(dot(n, l), 0.0)
    n_v = np.maximum(dot(n, v), 0.0)
    n_h, h_l, h_v = dot(n, h), dot(h, l), dot(h, v)
    metal = m["metallic"][:, None]
    c_diff = m["base"] * (1.0 - metal)
    f0 = 0.04 * (1.0 - metal) + m["base"] * metal
    f = fresnel_schlick(f0, h_v)
    spec = (distribution_ggx(n_h, m["alpha"]) * visibility_smith(n_l, n_v, h_l, h_v, m["alpha"]))[:, None]
    brdf = (1.0 - f) * c_diff / np.pi + f * spec
    return radiance * brdf * n_l[:, None]


def finish_shading(m: dict, c: np.ndarray) -> np.ndarray:
    return c + m["emissive"]
