"""Built-in scenes: the committed default scene, and procedural ones for tests and benchmarks."""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np

from polarbump_gl.builtin import primitives
from polarbump_gl.errors import InputError
from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.maps.decode import decode_normal_map, load_image
from polarbump_gl.scene.camera import Camera
from polarbump_gl.scene.light import Light
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh, merge
from polarbump_gl.scene.scene import Scene

DEFAULT_MESH = primitives.ASSETS_DIR / "default.obj"


@cache
def bump_map() -> np.ndarray:
    """The committed bump normal map, decoded (read once per process)."""
    return decode_normal_map(load_image(primitives.ASSETS_DIR / "bumps_normal.png"), "bumps_normal.png")


def _front(
    mesh: Mesh, name: str, eye: tuple[float, ...] = (0.0, 0.0, 4.2), light: tuple[float, ...] = (0.35, 0.45, 1.0)
) -> Scene:
    return Scene(
        mesh,
        Material(normal_map=bump_map()),
        Light(np.array(light)),
        Camera(np.array(eye), np.zeros(3), np.array([0.0, 1.0, 0.0]), 36.0),
        name,
    )


def _sphere() -> Mesh:
    return primitives.uv_sphere(1.0, 128, 64, uv_repeat=(8.0, 4.0), name="sphere")


def _mirrored() -> Mesh:
    """Two UV islands on a plane facing +Z; the right one is mirrored in u (w = -1)."""
    left = primitives.plane(1.0, 4, name="left").transformed(primitives.translation((-0.5, 0.0, 0.0)))
    right = primitives.plane(1.0, 4, name="right").transformed(primitives.translation((0.5, 0.0, 0.0)))
    right = Mesh(
        right.positions,
        right.normals,
        np.column_stack([1.0 - right.uvs[:, 0], right.uvs[:, 1]]),
        right.indices,
        None,
        "right",
    )
    m = merge([left, right], "mirrored")
    m = Mesh(m.positions, m.normals, m.uvs * 2.0, m.indices, None, m.name)
    return m.transformed(primitives.rotation((0.0, 1.0, 0.0), 25.0) @ primitives.rotation((1.0, 0.0, 0.0), -20.0))


def _with_tangents() -> Mesh:
    """A torus whose analytic tangents (d/du, w = +1) are supplied, not generated."""
    m = primitives.torus(0.8, 0.32, 96, 48, uv_repeat=(8.0, 2.0), name="torus-tangents")
    ring = m.positions - m.normals * 0.32
    t = np.column_stack([ring[:, 2], np.zeros(len(ring)), -ring[:, 0]])
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    m = Mesh(m.positions, m.normals, m.uvs, m.indices, np.column_stack([t, np.ones(len(t))]), m.name)
    return m.transformed(primitives.rotation((1.0, 0.0, 0.0), 50.0))


def default_scene() -> Scene:
    return scene_from_file(DEFAULT_MESH, name="default")


BUILTIN: dict[str, Callable[[], Scene]] = {
    "default": default_scene,
    "sphere-equator": lambda: _front(_sphere(), "sphere-equator"),
    "sphere-pole": lambda: _front(_sphere().transformed(primitives.rotation((1.0, 0.0, 0.0), 90.0)), "sphere-pole"),
    "plane": lambda: _front(primitives.plane(2.0, 8, uv_repeat=(2.0, 2.0)), "plane", eye=(0.6, -0.4, 3.2)),
    "torus": lambda: _front(
        primitives.torus(0.8, 0.32, 96, 48, uv_repeat=(8.0, 2.0)).transformed(
            primitives.rotation((1.0, 0.0, 0.0), 50.0)
        ),
        "torus",
    ),
    "mirrored": lambda: _front(_mirrored(), "mirrored", eye=(0.0, 0.0, 3.4)),
    "tangents": lambda: _front(_with_tangents(), "tangents"),
    "dense": lambda: _front(primitives.dense_sphere(), "dense"),  # the benchmark's 200k-triangle sphere
}
# Every built-in scene but the benchmark's 200k-triangle `dense`: what tests and tables loop over.
SMALL_SCENES = tuple(name for name in BUILTIN if name != "dense")


def builtin_scene(name: str) -> Scene:
    if name not in BUILTIN:
        raise InputError("--scene", f"unknown scene {name!r}; choose from {', '.join(BUILTIN)}")
    return BUILTIN[name]()
