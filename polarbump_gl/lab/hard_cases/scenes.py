"""The scenes the hard cases render beside the built-in ones."""

from __future__ import annotations

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.builtin.scenes import bump_map
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.scene import Scene


def make_scene(mesh: Mesh, eye, light, up=(0.0, 1.0, 0.0), name="scene", material=None) -> Scene:
    return Scene(
        mesh,
        material or Material(normal_map=bump_map()),
        Light(np.array(light, float)),
        Camera(np.array(eye, float), np.zeros(3), np.array(up, float), 36.0),
        name,
    )


def pole_top_scene() -> Scene:
    """The paper's pole faces the camera: a UV sphere around Z (the sphere-pole mesh, whose UV
    frame is smooth at +Y) seen from +Y, so N = +Y lies at the centre of the frame."""
    mesh = primitives.uv_sphere(1.0, 128, 64, uv_repeat=(8.0, 4.0), name="sphere").transformed(
        primitives.rotation((1.0, 0.0, 0.0), 90.0)
    )
    return make_scene(mesh, (0.0, 4.2, 0.0), (0.35, 1.0, 0.45), up=(0.0, 0.0, -1.0), name="pole-top")


def seam_scene() -> Scene:
    """A UV sphere around +Y seen from -Z: its duplicated-vertex UV seam (u = 0 | 1) and the
    polar angle's jump (beta = +-pi) both run down the middle of the frame."""
    mesh = primitives.uv_sphere(1.0, 128, 64, uv_repeat=(8.0, 4.0), name="sphere")
    return make_scene(mesh, (0.0, 0.0, -4.2), (-0.35, 0.45, -1.0), name="seam")


def pole_plane(tilt: float, sign: float = 1.0, n: int = 8) -> Scene:
    """A plane facing sign * Y whose vertex normals lean `tilt` (radians) off the axis, each
    vertex towards its own azimuth (golden-angle steps), so the interpolated normal's tiny
    x/z part points every way. UV frame: T = +X; the camera looks down the normal."""
    quad = primitives.plane(2.0, n, uv_repeat=(2.0, 2.0), name="pole-plane").transformed(
        primitives.rotation((1.0, 0.0, 0.0), -90.0 * sign)
    )
    k = np.arange(len(quad.positions))
    phi = k * np.pi * (3.0 - np.sqrt(5.0))
    nrm = np.column_stack(
        [np.sin(tilt) * np.cos(phi), sign * np.cos(tilt) * np.ones_like(phi), np.sin(tilt) * np.sin(phi)]
    )
    mesh = Mesh(quad.positions, nrm, quad.uvs, quad.indices, None, "pole-plane")
    return make_scene(
        mesh,
        (0.4, 3.0 * sign, 0.3),
        (0.35, 0.45 * sign, 1.0),
        up=(0.0, 0.0, -1.0),
        name=f"pole-plane {'+' if sign > 0 else '-'}Y tilt {tilt:g}",
    )
