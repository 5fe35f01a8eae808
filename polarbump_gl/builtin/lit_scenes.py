"""Built-in scenes under several punctual lights: the PBR scenes the tests hold every method to
and the benchmark's light-count axis. Deterministic: light k of a scene is the same in every
count, so 1, 2, 4 and 8 lights nest, and the kinds cycle directional, point, spot."""

from __future__ import annotations

import math

import numpy as np

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.scene.light import MAX_LIGHTS, PunctualLight
from polarbump_gl.scene.scene import Scene

KINDS = ("directional", "point", "spot")
# colours cycle too, so a light's contribution shows in the frame
_COLOURS = ((1.0, 0.95, 0.85), (0.5, 0.7, 1.0), (1.0, 0.6, 0.4), (0.7, 1.0, 0.6))


def punctual_set(scene: Scene, count: int) -> tuple[PunctualLight, ...]:
    """`count` lights around the scene's mesh, in front of its camera's side. Intensities are
    chosen so that each light alone gives about the directional light's irradiance at the centre
    (point and spot: candela = lux times the squared distance), and the sum stays near 1."""
    if not 1 <= count <= MAX_LIGHTS:
        raise ValueError(f"{count} lights: choose 1 to {MAX_LIGHTS}")
    lo, hi = scene.mesh.bounds
    centre, extent = (lo + hi) / 2, float(np.max(hi - lo)) or 1.0
    eye_dir = scene.camera.eye - centre
    eye_dir = eye_dir / (np.linalg.norm(eye_dir) or 1.0)
    up = np.array([0.0, 1.0, 0.0]) if abs(eye_dir[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    side = np.cross(up, eye_dir)
    side /= np.linalg.norm(side)
    up = np.cross(eye_dir, side)
    share = 1.6 / count  # total irradiance near 1.6 whatever the count
    out = []
    for k in range(count):
        angle = 2 * math.pi * k / MAX_LIGHTS + 0.4
        towards = eye_dir + 0.9 * (math.cos(angle) * side + math.sin(angle) * up)
        towards /= np.linalg.norm(towards)
        kind, colour = KINDS[k % 3], _COLOURS[k % 4]
        if kind == "directional":
            out.append(PunctualLight(kind, colour, share, direction=-towards))
            continue
        dist = 1.6 * extent
        pos = centre + dist * towards
        intensity = share * dist * dist
        if kind == "point":
            out.append(PunctualLight(kind, colour, intensity, position=pos, range=4.0 * extent))
        else:
            out.append(
                PunctualLight(
                    kind, colour, intensity, position=pos, direction=-towards, inner_cone=0.25, outer_cone=0.55
                )
            )
    return tuple(out)


def lit_scene(name: str, count: int, shading: str = "pbr", metallic: float = 0.35, roughness: float = 0.45) -> Scene:
    """Built-in scene `name` under punctual_set(count), shaded with `shading`; under pbr every
    material gets `metallic` and `roughness` (a half-metal, so both lobes show)."""
    scene = builtin_scene(name)
    for mat in scene.materials:
        mat.metallic, mat.roughness = metallic, roughness
    return scene.with_(lights=punctual_set(scene, count), shading=shading, name=f"{name}-{shading}-{count}")
