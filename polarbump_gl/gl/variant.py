"""The variant a method draws with a material: its #define flags, the vertex layout and the
interleaved buffer it reads (nothing more), glTF MASK's uniforms, and the runs of faces that
share a material. gl/renderer.py draws with these; the ISA compiler and the benchmark read them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.gl.lights import light_defines
from polarbump_gl.methods import attributes
from polarbump_gl.methods.record import Method, TextureInput
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh
from polarbump_gl.scene.scene import Scene
from polarbump_gl.shading.pbr.record import reads_uv as _reads_pbr_map
from polarbump_gl.shading.registry import get_model


def _reads_base_map(material: Material | None) -> bool:
    return material is not None and (
        material.base_color_map is not None or "ALPHA_MAP" in alpha_defines(material) or _reads_pbr_map(material)
    )


def reads_base_uv(material: Material | None, mesh: Mesh | None) -> bool:
    """The base colour (or MASK's alpha) reads the mesh's base_uvs (BASE_UV), not its uv."""
    return mesh is not None and mesh.base_uvs is not None and _reads_base_map(material)


def reads_uv(method: Method, material: Material | None = None, mesh: Mesh | None = None) -> bool:
    return method.uses_normal_map or (_reads_base_map(material) and not reads_base_uv(material, mesh))


def alpha_defines(material: Material | None) -> tuple[str, ...]:
    """glTF alphaMode MASK's flags (chunks/alpha_mask.glsl), for scene.frag and visibility.frag."""
    if material is None or material.alpha_cutoff is None:
        return ()
    return ("ALPHA_MASK", "ALPHA_MAP") if material.alpha_map is not None else ("ALPHA_MASK",)


def material_uniforms(material: Material, filter: str = "bilinear") -> dict[str, Any]:
    """The alpha test's values (chunks/alpha_mask.glsl)."""
    values: dict[str, Any] = {}
    if material.alpha_cutoff is not None:
        values["u_alpha"], values["u_alpha_cutoff"] = material.alpha, material.alpha_cutoff
        if material.alpha_map is not None:
            values["u_alpha_map"] = TextureInput(material.alpha_map, filter, material.base_wrap)
    return values


def vertex_layout(
    method: Method, material: Material | None = None, mesh: Mesh | None = None
) -> tuple[str, tuple[str, ...]]:
    """The buffer format and attribute names a method's program reads: nothing more."""
    fmt, names = attributes.layout(method.attributes, reads_uv(method, material, mesh))
    if reads_base_uv(material, mesh):
        return f"{fmt} 2f", (*names, "in_uv_base")
    return fmt, names


def method_defines(
    method: Method,
    material: Material,
    write_light_t: bool = False,
    scene: Scene | None = None,
    shading: str | None = None,
) -> tuple[str, ...]:
    """The #define flags of the variant that draws `method` with `material` (on `scene`'s mesh,
    for a method with per-mesh flags; without a scene, its default variant) under the shading
    model `shading` (default: the scene's, else blinn-phong)."""
    model = get_model(shading or (scene.shading if scene is not None else "blinn-phong"))
    defines = list(method.defines)
    defines += [model.define, *model.flags(material)]
    if scene is not None and method.scene_flags is not None:
        defines += method.scene_flags(scene)
    if not method.uses_normal_map:
        defines.append("NO_NORMAL_MAP")
    if material.base_color_map is not None:
        defines.append("HAS_BASE_MAP")
    defines += alpha_defines(material)
    if scene is not None and reads_base_uv(material, scene.mesh):
        defines.append("BASE_UV")
    if getattr(material, "double_sided", False):
        defines.append("DOUBLE_SIDED")
    if scene is not None:
        defines += light_defines(scene.punctual_lights())
    if write_light_t:
        defines.append("WRITE_TANGENT_LIGHT")
    return tuple(defines)


def vertex_light_dir(method: Method, scene: Scene) -> np.ndarray:
    """u_light_dir, the one light a vertex-lit method (tbn-vertex, polar-vertex) takes into
    tangent space per vertex: it interpolates one light's L'' and H'', so a scene with any other
    lighting is refused, never drawn with its first light alone."""
    direction = scene.vertex_light_direction()
    if direction is not None:
        return direction
    lights = scene.punctual_lights()
    if method.has("vertex-lit"):
        raise InputError(
            "--light",
            f"method {method.name} interpolates one directional light's L'' and H'' per vertex; "
            f"this scene has {len(lights)} light(s) ({', '.join(li.kind for li in lights)})",
        )
    return np.asarray(scene.light.direction)  # not read: the program has no u_light_dir


def material_runs(scene: Scene) -> list[tuple[Material, int, int]]:
    """(material, first face, face count) for each run of faces sharing a material."""
    fm, n = scene.mesh.face_materials, len(scene.mesh.indices)
    mats = scene.materials
    if fm is None or len(mats) == 1:
        return [(scene.material, 0, n)]
    if fm.max() >= len(mats):
        raise ValueError(f"mesh {scene.mesh.name} uses material {fm.max()}, scene has {len(mats)}")
    starts = np.flatnonzero(np.r_[True, fm[1:] != fm[:-1]])
    ends = np.r_[starts[1:], n]
    return [(mats[fm[a]], int(a), int(b - a)) for a, b in zip(starts, ends)]


def interleaved(mesh: Mesh, names: tuple[str, ...], with_uv: bool = True, with_base_uv: bool = False) -> np.ndarray:
    """(V, k) float32: position, normal, uv (when read), the attributes `names` and (with_base_uv)
    the mesh's base_uvs last (vertex_layout's in_uv_base), per vertex in attributes.layout's order,
    filled column block by column block into one float32 array (no float64 hstack of every column
    first: half the peak memory)."""
    cols = [mesh.positions, mesh.normals] + ([mesh.uvs] if with_uv else [])
    cols += [attributes.ATTRIBUTES[n].compute(mesh) for n in names]
    cols += [mesh.base_uvs] if with_base_uv and mesh.base_uvs is not None else []
    out = np.empty((len(mesh.positions), sum(c.shape[1] for c in cols)), np.float32)
    at = 0
    for c in cols:
        out[:, at : at + c.shape[1]] = c
        at += c.shape[1]
    return out


def bytes_per_vertex(method: Method, material: Material | None = None) -> int:
    fmt, _ = vertex_layout(method, material)
    return sum(int(part[:-1]) * 4 for part in fmt.split())
