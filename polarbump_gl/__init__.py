"""polarbump_gl: headless normal mapping with the polar-coordinate method of Romaniuk et al.
(2012) and the classic TBN matrix, checked against a float64 NumPy reference.

    from polarbump_gl import Renderer, builtin_scene
    frame = Renderer().render(builtin_scene("default"), "polar", (800, 600))
    frame.color  # (H, W, 3) float32 linear RGB, row 0 = top; frame.mask: covered pixels
"""
from .camera import Camera
from .errors import ContextError, InputError, PolarbumpError
from .light import Light
from .loader import scene_from_file
from .material import Material
from .mesh import Mesh
from .methods import METHODS, get_method
from .renderer import Frame, Renderer
from .scene import Scene
from .scenes import builtin_scene

__all__ = ["Camera", "ContextError", "Frame", "InputError", "Light", "METHODS", "Material", "Mesh",
           "PolarbumpError", "Renderer", "Scene", "builtin_scene", "get_method", "scene_from_file"]
__version__ = "0.1.0"
