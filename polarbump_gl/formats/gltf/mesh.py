"""glTF/GLB primitives (reader.py reads them) as one Mesh with one material per glTF material."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.gltf.pbr import TEXTURES as PBR_TEXTURES
from polarbump_gl.formats.gltf.reader import read_gltf_scene
from polarbump_gl.formats.gltf.texture_transform import in_our_uvs
from polarbump_gl.formats.sources import MaterialSource, MeshFile
from polarbump_gl.geometry.tangents import tangents_for
from polarbump_gl.scene.mesh import Mesh, merge
from polarbump_gl.scene.tangent_split import split_for_tangents
from polarbump_gl.vectors import unit_rows

log = logging.getLogger("polarbump_gl")


def _texcoords(prim, tex_coord: int, matrix: np.ndarray, mat, path: Path, where: str) -> np.ndarray:
    """TEXCOORD_<tex_coord> (our convention, reader.py) under a KHR_texture_transform `matrix`
    (glTF UV space)."""
    if tex_coord >= len(prim.texcoords):
        raise InputError(
            path, f"{where}: material {mat.name!r} reads TEXCOORD_{tex_coord}, which the primitive does not have"
        )
    uv = prim.texcoords[tex_coord]
    if np.array_equal(matrix, np.eye(3)):
        return uv
    ours = in_our_uvs(matrix)
    return uv @ ours[:2, :2].T + ours[:2, 2]


def _uv_sets(prim, mat, path: Path, where: str) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(uv, its transform in glTF UV space, base_uvs): uv is the normal map's coordinates (the
    tangent frame follows them), else the base colour's; base_uvs the base colour's where they
    differ (another TEXCOORD set or another transform), else None."""
    pbr_maps = [mat.pbr[f] for f in PBR_TEXTURES if f in mat.pbr and mat.pbr[f][0] is not None]
    if mat.normal_image is None and mat.base_color_image is None and pbr_maps:
        # only pbr maps: the first one's coordinates (pbr_coordinates reads the rest by them)
        first_map = pbr_maps[0]
        return _texcoords(prim, first_map[1], first_map[2], mat, path, where), first_map[2], None
    if mat.normal_image is None and mat.base_color_image is None:
        # untextured: TEXCOORD_0 as it is, for a map given on the command line (--normal-map)
        uv = prim.texcoords[0] if prim.texcoords else np.zeros((len(prim.positions), 2))
        return uv, np.eye(3), None
    own = (mat.normal_texcoord, mat.normal_transform) if mat.normal_image is not None else None
    base = (mat.base_color_texcoord, mat.base_color_transform) if mat.base_color_image is not None else None
    first = own if own is not None else base
    assert first is not None  # one of the two maps exists (the untextured case returned above)
    uv = _texcoords(prim, first[0], first[1], mat, path, where)
    if base is None or (base[0] == first[0] and np.array_equal(base[1], first[1])):
        return uv, first[1], None
    return uv, first[1], _texcoords(prim, base[0], base[1], mat, path, where)


def pbr_coordinates(mat, path: Path) -> dict[str, str]:
    """For each pbr map, the coordinate set it reads: "uv" where its texCoord and transform are
    the normal map's (the mesh's uv), else "base" (the base colour's, base_uvs where the mesh has
    them). A map on a third set is read at the base colour's, with a warning: the mesh carries two."""
    own = (mat.normal_texcoord, mat.normal_transform) if mat.normal_image is not None else None
    base = (mat.base_color_texcoord, mat.base_color_transform) if mat.base_color_image is not None else None
    out: dict[str, str] = {}
    for field_name in PBR_TEXTURES:
        if field_name not in mat.pbr or mat.pbr[field_name][0] is None:
            continue
        _, tc, matrix, _ = mat.pbr[field_name]

        def same(ref, tc=tc, matrix=matrix) -> bool:
            return ref is not None and ref[0] == tc and np.array_equal(ref[1], matrix)

        if same(own) or (own is None and base is None):
            out[field_name] = "uv"
        else:
            out[field_name] = "base"
            if not same(base) and base is not None:
                log.warning(
                    "%s: material %r: %s reads TEXCOORD_%d under its own transform; read at the base colour's",
                    path,
                    mat.name,
                    PBR_TEXTURES[field_name],
                    tc,
                )
    return out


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
    KHR_texture_transform applied (and to a file's tangents), the base colour's own set and
    transform as base_uvs where they differ, flat normals if none."""
    uv, matrix, base_uv = _uv_sets(prim, mat, path, where)
    pos, idx, tan = prim.positions, prim.indices, prim.tangents
    nrm = prim.normals
    if nrm is None:  # glTF: without NORMAL the surface is flat-shaded
        corners = idx.reshape(-1)
        pos, uv = pos[corners], uv[corners]
        base_uv = None if base_uv is None else base_uv[corners]
        tan = None if tan is None else tan[corners]
        p = pos.reshape(-1, 3, 3)
        face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        length = np.linalg.norm(face_n, axis=1, keepdims=True)
        nrm = np.repeat(face_n / np.where(length > 0, length, 1.0), 3, axis=0)  # zero: Mesh fills in
        idx = np.arange(len(corners)).reshape(-1, 3)
    if tan is not None and not np.array_equal(matrix, np.eye(3)):
        tan = transformed_tangents(unit_rows(nrm)[0], tan, in_our_uvs(matrix))
    return Mesh(pos, nrm, uv, idx, tan, str(path), base_uvs=base_uv)


def _with_generated_tangents(m: Mesh) -> Mesh:
    s = split_for_tangents(m)
    return Mesh(s.positions, s.normals, s.uvs, s.indices, tangents_for(s), s.name, base_uvs=s.base_uvs)


def load_gltf(p: Path) -> MeshFile:
    prims, lights = read_gltf_scene(p)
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
        src = MaterialSource(
            m.name, m.normal_image, m.normal_scale, None, 1.0, m.base_color_image, base, double_sided=m.double_sided
        )
        src.normal_wrap, src.base_wrap = m.normal_wrap, m.base_color_wrap
        if m.alpha_cutoff is not None:
            src.alpha_cutoff, src.alpha = m.alpha_cutoff, float(m.base_color_factor[3])
            src.alpha_map = m.base_color_image  # its alpha channel, if it has one (materials.py)
        src.pbr = {**m.pbr, "uv": pbr_coordinates(m, p)}
        sources.append(src)
    return MeshFile(merge(meshes, str(p)), sources, lights=tuple(lights))
