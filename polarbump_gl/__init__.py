"""polarbump_gl: headless normal mapping with the polar-coordinate method of Romaniuk et al.
(2012) and the classic TBN matrix, checked against a float64 NumPy reference.

    from polarbump_gl import Renderer, builtin_scene
    frame = Renderer().render(builtin_scene("default"), "polar", (800, 600))
    frame.color  # (H, W, 3) float32 linear RGB, row 0 = top; frame.mask: covered pixels
"""

from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.errors import ContextError, InputError, PolarbumpError
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.gl.renderer import Frame, Renderer
from polarbump_gl.methods.registry import METHODS, get_method
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.scene import Scene

__all__ = [
    "Camera",
    "ContextError",
    "Frame",
    "InputError",
    "Light",
    "METHODS",
    "Material",
    "Mesh",
    "PolarbumpError",
    "Renderer",
    "Scene",
    "builtin_scene",
    "get_method",
    "scene_from_file",
]
__version__ = "0.1.0"
