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
    # Reading `mesh` gives the mesh split where MikkTSpace gives a vertex's corners different
    # frames (scene/tangent_split.py), built on first read and cached per mesh; a method that
    # reads no tangent is drawn on `given_mesh` (for_method), and builds none.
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
    # True on the view for_method(False) gives: `mesh` is then the mesh as given, unsplit
    tangent_free: bool = field(default=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.camera is None:  # the split only copies vertices: the same bounds
            self.camera = Camera.framing(self.given_mesh.positions)
        check_light_count(self.lights, f"scene {self.name}")

    @property
    def given_mesh(self) -> Mesh:
        """The mesh as the Scene was given it, never split."""
        mesh: Mesh = self.__dict__["_given_mesh"]
        return mesh

    def vertex_light_direction(self) -> np.ndarray | None:
        """Towards the one directional light a vertex-lit method takes into tangent space per
        vertex (tbn-vertex, polar-vertex); None when the scene is lit otherwise."""
        lights = self.punctual_lights()
        return -lights[0].direction if len(lights) == 1 and lights[0].kind == "directional" else None

    def punctual_lights(self) -> tuple[PunctualLight, ...]:
        """The lights one pass draws: `lights`, or `light` as one directional light. Directional
        lights first, then point, then spot lights (each kind in its given order): the shader's
        variant counts each kind (gl/lights.py light_defines), so a light's kind is known when
        it compiles, as three.js's NUM_DIR_LIGHTS and NUM_POINT_LIGHTS make it."""
        if not self.lights:
            return (PunctualLight.from_light(self.light),)
        return tuple(sorted(self.lights, key=lambda li: KINDS.index(li.kind)))

    @property
    def materials(self) -> list[Material]:
        """Every material, numbered as mesh.face_materials numbers them."""
        return [self.material, *self.extra_materials]

    def for_method(self, reads_tangents: bool) -> Scene:
        """The scene a method draws: itself for one that reads tangents (the split mesh, one
        exact tangent per vertex), else a view on the given mesh, whose vertices hold the same
        values (a split only copies them), so the frame is the same without the tangents."""
        if reads_tangents or self.tangent_free or self.given_mesh.tangents is not None:
            return self
        return self.with_(tangent_free=True)

    def with_(self, **changes: Any) -> Scene:
        # the given mesh, not the split one: replace() reading `mesh` would build the split
        return replace(self, **{"mesh": self.given_mesh, **changes})


def _mesh(scene: Scene) -> Mesh:
    given: Mesh = scene.__dict__["_given_mesh"]
    return given if scene.tangent_free else split_for_tangents(given)


def _set_mesh(scene: Scene, mesh: Mesh) -> None:
    scene.__dict__["_given_mesh"] = mesh


# a property over the dataclass field (set after the class: a property in the class body would
# be taken for the field's default), so every reader of scene.mesh gets the split mesh lazily
Scene.mesh = property(_mesh, _set_mesh)  # type: ignore[assignment]
