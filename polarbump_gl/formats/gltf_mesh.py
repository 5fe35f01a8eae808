"""glTF/GLB primitives (gltf.py reads them) as one Mesh with one material per glTF material."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.gltf import read_gltf
from polarbump_gl.formats.sources import MaterialSource, MeshFile
from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.scene.mesh import Mesh, merge
from polarbump_gl.scene.tangent_split import split_for_tangents

log = logging.getLogger("polarbump_gl")


def _gltf_part(prim, mat, path: Path, where: str) -> Mesh:
    """One glTF primitive as a Mesh: the normal map's TEXCOORD set as uv, flat normals if none."""
    uv_set = mat.normal_texcoord if mat.normal_image is not None else mat.base_color_texcoord
    if (
        mat.normal_image is not None
        and mat.base_color_image is not None
        and mat.normal_texcoord != mat.base_color_texcoord
    ):
        log.warning(
            "%s: material %s: baseColorTexture reads TEXCOORD_%d, normalTexture TEXCOORD_%d; both use TEXCOORD_%d here",
            path,
            mat.name,
            mat.base_color_texcoord,
            mat.normal_texcoord,
            uv_set,
        )
    pos, idx, tan = prim.positions, prim.indices, prim.tangents
    if uv_set < len(prim.texcoords):
        uv = prim.texcoords[uv_set]
    elif mat.normal_image is not None or mat.base_color_image is not None:
        raise InputError(
            path, f"{where}: material {mat.name!r} reads TEXCOORD_{uv_set}, which the primitive does not have"
        )
    else:
        uv = np.zeros((len(pos), 2))  # untextured: nothing follows the UVs
    nrm = prim.normals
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


def _with_generated_tangents(m: Mesh) -> Mesh:
    s = split_for_tangents(m)
    return Mesh(s.positions, s.normals, s.uvs, s.indices, tangents_for(s), s.name)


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
        # merge() keeps tangents only when every part has them: generate the missing ones, on
        # each part split where its corners' MikkTSpace frames differ
        meshes = [m if m.tangents is not None else _with_generated_tangents(m) for m in meshes]
    if len(gl_mats) > 1:
        for (k, _), m in zip(parts, meshes):
            m.face_materials = np.full(len(m.indices), k, np.int64)
    sources = []
    for m in gl_mats:
        base = tuple(float(x) for x in m.base_color_factor[:3])
        sources.append(
            MaterialSource(
                m.name, m.normal_image, m.normal_scale, None, 1.0, m.base_color_image, base, double_sided=m.double_sided
            )
        )
    return MeshFile(merge(meshes, str(p)), sources)
