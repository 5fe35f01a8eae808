"""The uniforms of shaders/chunks/lights.glsl for a scene's punctual lights."""

from __future__ import annotations

import numpy as np

from polarbump_gl.scene.light import MAX_LIGHTS, PunctualLight

_KIND = {"directional": 0.0, "point": 1.0, "spot": 2.0}  # u_light_position's w


def light_uniforms(lights: tuple[PunctualLight, ...]) -> dict:
    """u_light_count and the four MAX_LIGHTS-long arrays of chunks/lights.glsl (flat float32)."""
    pos, vec, rad, fall = (np.zeros((MAX_LIGHTS, k), np.float32) for k in (4, 3, 3, 3))
    for i, li in enumerate(lights):
        pos[i] = (*li.position, _KIND[li.kind])
        vec[i] = -li.direction if li.kind == "directional" else li.direction
        rad[i] = np.asarray(li.color) * li.intensity
        scale, offset = li.spot_scale_offset if li.kind == "spot" else (0.0, 0.0)
        fall[i] = (0.0 if li.range is None else 1.0 / li.range, scale, offset)
    return {
        "u_light_count": len(lights),
        "u_light_position": pos.reshape(-1),
        "u_light_vector": vec.reshape(-1),
        "u_light_radiance": rad.reshape(-1),
        "u_light_falloff": fall.reshape(-1),
    }
