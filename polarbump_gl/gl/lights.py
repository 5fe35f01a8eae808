"""The uniforms of shaders/chunks/lights.glsl for a scene's punctual lights."""

from __future__ import annotations

import numpy as np

from polarbump_gl.scene.light import MAX_LIGHTS, PunctualLight

_KIND = {"directional": 0.0, "point": 1.0, "spot": 2.0}  # u_light_position's w


def light_defines(lights: tuple[PunctualLight, ...]) -> tuple[str, ...]:
    """The #defines that size a variant's light loop: how many lights of each kind it draws, so
    the loop unrolls and each light's branch is chosen when the shader compiles (a dynamic loop
    over a uniform count cost the one-light paper scene 3x its ACO instructions)."""
    counts = {k: sum(li.kind == k for li in lights) for k in ("directional", "point", "spot")}
    return (
        f"DIRECTIONAL_LIGHTS {counts['directional']}",
        f"POINT_LIGHTS {counts['point']}",
        f"SPOT_LIGHTS {counts['spot']}",
    )


def light_uniforms(lights: tuple[PunctualLight, ...]) -> dict:
    """The four arrays of chunks/lights.glsl, one row per light (flat float32), in the order
    Scene.punctual_lights gives: the variant's light_defines count each kind."""
    if len(lights) > MAX_LIGHTS:
        raise ValueError(f"{len(lights)} lights; one pass draws at most {MAX_LIGHTS}")
    pos, vec, rad, fall = (np.zeros((len(lights), k), np.float32) for k in (4, 3, 3, 3))
    for i, li in enumerate(lights):
        pos[i] = (*li.position, _KIND[li.kind])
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
