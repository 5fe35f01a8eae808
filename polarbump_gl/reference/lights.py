"""float64 mirror of shaders/chunks/lights.glsl, function by function (its uniforms: gl/lights.py)."""

from __future__ import annotations

import numpy as np

from polarbump_gl.scene.light import PunctualLight
from polarbump_gl.vectors import dot


def light_at(light: PunctualLight, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(L (P, 3), radiance (P, 3)) at world positions p (P, 3)."""
    colour = np.asarray(light.color, dtype=np.float64) * light.intensity
    if light.kind == "directional":
        return np.broadcast_to(-light.direction, p.shape), np.broadcast_to(colour, p.shape)
    d = light.position - p
    dist2 = np.maximum(dot(d, d), 1e-12)
    l = d / np.sqrt(dist2)[:, None]
    inv_range = 0.0 if light.range is None else 1.0 / light.range
    r2 = dist2 * inv_range * inv_range
    attenuation = np.clip(1.0 - r2 * r2, 0.0, 1.0) / dist2
    if light.kind == "spot":
        scale, offset = light.spot_scale_offset
        a = np.clip(dot(np.broadcast_to(light.direction, l.shape), -l) * scale + offset, 0.0, 1.0)
        attenuation = attenuation * a * a
    return l, colour * attenuation[:, None]


def view_in_tangent(l_t: np.ndarray, h_t: np.ndarray) -> np.ndarray:
    hh = dot(h_t, h_t)[:, None]
    return np.where(hh > 0.0, 2.0 * dot(l_t, h_t)[:, None] * h_t - l_t, -l_t)
