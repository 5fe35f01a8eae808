"""The uniforms of shaders/chunks/lights.glsl for a scene's punctual lights."""

from __future__ import annotations

import numpy as np

from polarbump_gl.scene.light import KINDS, MAX_LIGHTS, PunctualLight


def light_defines(lights: tuple[PunctualLight, ...]) -> tuple[str, ...]:
    """The #defines that size a variant's light loop: how many lights of each kind it draws, so
    the loop unrolls and each light's branch is chosen when the shader compiles (a dynamic loop
    over a uniform count cost the one-light paper scene 3x its ACO instructions)."""
    return tuple(f"{kind.upper()}_LIGHTS {sum(li.kind == kind for li in lights)}" for kind in KINDS)


def light_uniforms(lights: tuple[PunctualLight, ...]) -> dict:
    """The four arrays of chunks/lights.glsl, one row per light (flat float32), in the order
    Scene.punctual_lights gives: the variant's light_defines count each kind."""
    if len(lights) > MAX_LIGHTS:
        raise ValueError(f"{len(lights)} lights; one pass draws at most {MAX_LIGHTS}")
    pos, vec, rad, fall = (np.zeros((len(lights), k), np.float32) for k in (4, 3, 3, 3))
    for i, li in enumerate(lights):
        pos[i] = (*li.position, KINDS.index(li.kind))  # w: the kind, 0 directional, 1 point, 2 spot
        vec[i] = -li.direction if li.kind == "directional" else li.direction
        rad[i] = np.asarray(li.color) * li.intensity
        scale, offset = li.spot_scale_offset if li.kind == "spot" else (0.0, 0.0)
        fall[i] = (0.0 if li.range is None else 1.0 / li.range, scale, offset)
    return {
        "u_light_position": pos.reshape(-1),
        "u_light_vector": vec.reshape(-1),
        "u_light_radiance": rad.reshape(-1),
        "u_light_falloff": fall.reshape(-1),
    }
