"""float64 mirror of blinn_phong.glsl, function by function (arrays (P, 3) for vec3)."""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.vectors import dot


def shading_inputs(material: Any, uv: np.ndarray, base_uv: np.ndarray, base: np.ndarray, texture: Any) -> dict:
    return {"base": base, "kd": material.kd, "ks": material.ks, "shininess": material.shininess}


def ambient_term(m: dict, ambient: float) -> np.ndarray:
    return ambient * np.asarray(m["base"], dtype=np.float64)


def direct_term(n, l, h, v, m: dict, radiance: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        diffuse = np.maximum(dot(n, l), 0.0)[..., None]
        specular = np.maximum(dot(n, h), 0.0)[..., None] ** m["shininess"]
        return radiance * (m["kd"] * m["base"] * diffuse + m["ks"] * specular)


def finish_shading(m: dict, c: np.ndarray) -> np.ndarray:
    return c
