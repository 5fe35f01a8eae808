"""Scene: what one frame needs, and nothing more."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import KINDS, Light, PunctualLight, check_light_count
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.tangent_split import split_for_tangents


@dataclass
class Scene:
    mesh: Mesh
    material: Material = field(default_factory=Material)
    light: Light = field(default_factory=Light)
    # None (the default) becomes Camera.framing(mesh.positions) in __post_init__, so a Scene's
    # camera is always a Camera
    camera: Camera = None  # type: ignore[assignment]
    name: str = "scene"
    # Materials 1, 2, ... for a mesh with face_materials; `material` is number 0.
    extra_materials: tuple[Material, ...] = ()
    # Punctual lights (KHR_lights_punctual, --light); none: `light`'s direction alone. `light`
    # keeps the ambient term either way.
    lights: tuple[PunctualLight, ...] = ()
    # The shading model's name (polarbump_gl/shading/): blinn-phong (the paper's) or pbr.
    shading: str = "blinn-phong"

    def __post_init__(self) -> None:
        # every consumer (renderer, reference, methods) draws the mesh split where MikkTSpace
        # gives a vertex's corners different frames (scene/tangent_split.py); cached per mesh
        self.mesh = split_for_tangents(self.mesh)
        if self.camera is None:
            self.camera = Camera.framing(self.mesh.positions)
        check_light_count(self.lights, f"scene {self.name}")

    def vertex_light_direction(self) -> np.ndarray | None:
        """Towards the one directional light a vertex-lit method takes into tangent space per
        vertex (tbn-vertex, polar-vertex); None when the scene is lit otherwise."""
        lights = self.punctual_lights()
        return -lights[0].direction if len(lights) == 1 and lights[0].kind == "directional" else None

    def punctual_lights(self) -> tuple[PunctualLight, ...]:
        """The lights one pass draws: `lights`, or `light` as one directional light. Directional
        lights first, then point, then spot lights (each kind in its given order): the shader's
        variant counts each kind (gl/variant.py light_defines), so a light's kind is known when
        it compiles, as three.js's NUM_DIR_LIGHTS and NUM_POINT_LIGHTS make it."""
        if not self.lights:
            return (PunctualLight.from_light(self.light),)
        return tuple(sorted(self.lights, key=lambda li: KINDS.index(li.kind)))

    @property
    def materials(self) -> list[Material]:
        """Every material, numbered as mesh.face_materials numbers them."""
        return [self.material, *self.extra_materials]

    def with_(self, **changes: Any) -> Scene:
        return replace(self, **changes)
