"""glTF/GLB primitives (gltf.py reads them) as one Mesh with one material per glTF material."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.gltf import read_gltf
from polarbump_gl.formats.gltf_texture import in_our_uvs
from polarbump_gl.formats.sources import MaterialSource, MeshFile
from polarbump_gl.geometry.tangents import compute_tangents
from polarbump_gl.scene.mesh import Mesh, merge
from polarbump_gl.vectors import unit_rows

log = logging.getLogger("polarbump_gl")


def _uv_sets(prim, mat, path: Path, where: str) -> tuple[int, np.ndarray]:
    """(the TEXCOORD set the mesh's uv holds, the KHR_texture_transform applied to it, in glTF
    UV space): the normal map's, else the base colour's. The base colour reads the same set
    through its own transform relative to that one (base_uv in load_gltf)."""
    if mat.normal_image is None:
        return mat.base_color_texcoord, mat.base_color_transform
    if mat.base_color_image is not None and mat.normal_texcoord != mat.base_color_texcoord:
        log.warning(
            "%s: material %s: baseColorTexture reads TEXCOORD_%d, normalTexture TEXCOORD_%d; both use TEXCOORD_%d here",
            path,
            mat.name,
            mat.base_color_texcoord,
            mat.normal_texcoord,
            mat.normal_texcoord,
        )
    return mat.normal_texcoord, mat.normal_transform


def transformed_tangents(normals: np.ndarray, tangents: np.ndarray, uv_matrix: np.ndarray) -> np.ndarray:
    """A file's tangent frame (T, w: B = w cross(N, T), towards +v in our UVs) for the UVs
    after an affine map `uv_matrix` (3x3, our UV space): the map's x and y axes on the surface
    are d P / d u' and d P / d v' = [T B] A^-1 (A its linear part), so a rotated normal map's
    frame rotates with it. T' is made orthogonal to N; w' is the side B' falls on."""
    n = normals
    t, w = tangents[:, :3], tangents[:, 3:4]
    b = w * np.cross(n, t)
    inv = np.linalg.inv(uv_matrix[:2, :2])
    t2 = inv[0, 0] * t + inv[1, 0] * b
    b2 = inv[0, 1] * t + inv[1, 1] * b
    t2 = t2 - np.sum(t2 * n, axis=1, keepdims=True) * n
    t2 = unit_rows(t2)[0]
    w2 = np.where(np.sum(np.cross(n, t2) * b2, axis=1) < 0, -1.0, 1.0)
    return np.column_stack([t2, w2])


def _gltf_part(prim, mat, path: Path, where: str) -> Mesh:
    """One glTF primitive as a Mesh: the normal map's TEXCOORD set as uv, its
    KHR_texture_transform applied (and to a file's tangents), flat normals if none."""
    uv_set, matrix = _uv_sets(prim, mat, path, where)
    pos, idx, tan = prim.positions, prim.indices, prim.tangents
    ours = in_our_uvs(matrix)
    if uv_set < len(prim.texcoords):
        uv = prim.texcoords[uv_set]  # already in our convention (gltf.py)
        if not np.array_equal(matrix, np.eye(3)):
            uv = uv @ ours[:2, :2].T + ours[:2, 2]
    elif mat.normal_image is not None or mat.base_color_image is not None:
        raise InputError(
            path, f"{where}: material {mat.name!r} reads TEXCOORD_{uv_set}, which the primitive does not have"
        )
    else:
        uv = np.zeros((len(pos), 2))  # untextured: nothing follows the UVs
    nrm = prim.normals
    if tan is not None and nrm is not None and not np.array_equal(matrix, np.eye(3)):
        tan = transformed_tangents(unit_rows(nrm)[0], tan, ours)
    if nrm is None:  # glTF: without NORMAL the surface is flat-shaded
        corners = idx.reshape(-1)
        pos, uv = pos[corners], uv[corners]
        tan = None if tan is None else tan[corners]
        p = pos.reshape(-1, 3, 3)
        face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        length = np.linalg.norm(face_n, axis=1, keepdims=True)
        nrm = np.repeat(face_n / np.where(length > 0, length, 1.0), 3, axis=0)  # zero: Mesh fills in
        idx = np.arange(len(corners)).reshape(-1, 3)
    return Mesh(pos, nrm, uv, idx, tan, str(path))


def load_gltf(p: Path) -> MeshFile:
    prims = read_gltf(p)
    if not prims:
        raise InputError(p, "the glTF scene holds no triangle primitives")
    gl_mats: list = []  # GltfMaterial objects, numbered in order of first use
    parts: list[tuple[int, Mesh]] = []
    for i, prim in enumerate(prims):
        if not any(prim.material is m for m in gl_mats):
            gl_mats.append(prim.material)
        k = next(j for j, m in enumerate(gl_mats) if m is prim.material)
        parts.append((k, _gltf_part(prim, prim.material, p, f"primitive {i}")))
    parts.sort(key=lambda kp: kp[0])  # stable: one run of faces per material
    meshes = [m for _, m in parts]
    if any(m.tangents is not None for m in meshes) and not all(m.tangents is not None for m in meshes):
        # merge() keeps tangents only when every part has them: generate the missing ones
        meshes = [
            m if m.tangents is not None else Mesh(m.positions, m.normals, m.uvs, m.indices, compute_tangents(m), m.name)
            for m in meshes
        ]
    if len(gl_mats) > 1:
        for (k, _), m in zip(parts, meshes):
            m.face_materials = np.full(len(m.indices), k, np.int64)
    sources = []
    for m in gl_mats:
        base = tuple(float(x) for x in m.base_color_factor[:3])
        src = MaterialSource(
            m.name, m.normal_image, m.normal_scale, None, 1.0, m.base_color_image, base, double_sided=m.double_sided
        )
        if m.base_color_image is not None and m.normal_image is not None:
            # the base colour read through its own transform from the normal map's coordinates
            src.base_uv = in_our_uvs(m.base_color_transform) @ np.linalg.inv(in_our_uvs(m.normal_transform))
        if m.alpha_cutoff is not None:
            src.alpha_cutoff, src.alpha = m.alpha_cutoff, float(m.base_color_factor[3])
            src.alpha_map = m.base_color_image  # its alpha channel, if it has one (materials.py)
        sources.append(src)
    return MeshFile(merge(meshes, str(p)), sources)
