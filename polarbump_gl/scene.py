"""Scene: what one frame needs, and nothing more."""
from __future__ import annotations

from dataclasses import dataclass, field, replace

from .camera import Camera
from .light import Light
from .material import Material
from .mesh import Mesh


@dataclass
class Scene:
    mesh: Mesh
    material: Material = field(default_factory=Material)
    light: Light = field(default_factory=Light)
    camera: Camera | None = None  # None: Camera.framing(mesh.bounds)
    name: str = "scene"

    def __post_init__(self):
        if self.camera is None:
            self.camera = Camera.framing(self.mesh.bounds)

    def with_(self, **changes) -> "Scene":
        return replace(self, **changes)
