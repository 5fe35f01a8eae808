"""Loading meshes and their materials from files.

glTF/GLB goes through our own reader (gltf.py), which keeps TANGENT, normalTexture.scale
and texCoord, doubleSided, node transforms and every primitive. OBJ, PLY, OFF and STL go
through trimesh; for OBJ the MTL is parsed here (norm, map_Bump/bump with -bm, map_Kd,
Kd/Ks/Ns), paths relative to the MTL file. Several materials in one file become
Mesh.face_materials plus Scene.extra_materials. See docs/conventions.md.
"""

from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.files import note_read
from polarbump_gl.formats.gltf import read_gltf
from polarbump_gl.formats.heightmap import DEFAULT_STRENGTH, height_from_texels, height_to_normal, load_height
from polarbump_gl.formats.obj_fast import read_obj
from polarbump_gl.formats.textures import decode_normal_map, image_to_array, load_image, srgb_to_linear
from polarbump_gl.geometry.tangents import compute_tangents
from polarbump_gl.progress import Stage
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.mesh import Mesh, angle_weighted_normals, merge
from polarbump_gl.scene.scene import Scene

log = logging.getLogger("polarbump_gl")

MESH_SUFFIXES = {".obj", ".ply", ".glb", ".gltf", ".off", ".stl"}


@dataclass
class MaterialSource:
    """One material as the file describes it, before its images are decoded."""

    name: str = "material"
    normal_map: object = None  # a Path, a PIL image (embedded in a glTF), or None
    normal_scale: float = 1.0  # glTF normalTexture.scale (scales the map's xy)
    height_map: Path | None = None  # MTL map_Bump / bump
    bump_multiplier: float = 1.0  # MTL -bm
    base_color_map: object = None  # sRGB-encoded; a Path or a PIL image
    base_color: tuple | None = None  # linear RGB (glTF baseColorFactor)
    kd: float | None = None
    ks: float | None = None
    shininess: float | None = None
    double_sided: bool = False


@dataclass
class MeshFile:
    """What a mesh file brought: the mesh (face_materials numbers `materials`), and them."""

    mesh: Mesh
    materials: list[MaterialSource] = field(default_factory=lambda: [MaterialSource()])


# -- OBJ / MTL -----------------------------------------------------------------------------
# Texture-statement options and how many arguments each takes (-o, -s, -t take 1 to 3 numbers).
_MTL_OPTIONS = {
    "-blendu": 1,
    "-blendv": 1,
    "-bm": 1,
    "-boost": 1,
    "-cc": 1,
    "-clamp": 1,
    "-imfchan": 1,
    "-mm": 2,
    "-texres": 1,
    "-type": 1,
    "-o": 3,
    "-s": 3,
    "-t": 3,
}


def _is_number(tok: str) -> bool:
    try:
        float(tok)
        return True
    except ValueError:
        return False


def parse_texture_statement(rest: str) -> tuple[str, dict]:
    """'-bm 0.5 -o 0 0 my tex.png' -> ('my tex.png', {'-bm': ['0.5'], '-o': ['0', '0']})."""
    toks, opts, i = rest.split(), {}, 0
    while i < len(toks) and toks[i].lower() in _MTL_OPTIONS:
        name, n = toks[i].lower(), _MTL_OPTIONS[toks[i].lower()]
        args = []
        i += 1
        while len(args) < n and i < len(toks) - 1 and (n < 3 or _is_number(toks[i])):
            args.append(toks[i])
            i += 1
        opts[name] = args
    return " ".join(toks[i:]), opts


def _texture_file(mtl: Path, name: str) -> Path | None:
    """The file a texture statement names, relative to the MTL; None (after a warning) if absent."""
    candidates = [mtl.parent / name, mtl.parent / name.replace("\\", "/")]
    candidates.append(mtl.parent / Path(name.replace("\\", "/")).name)  # an absolute path from elsewhere
    for c in candidates:
        if c.is_file():
            if c != candidates[0]:
                log.warning("%s: texture %s not found; using %s", mtl, candidates[0], c)
            return c
    log.warning("%s: texture %s not found; rendering without it", mtl, candidates[0])
    return None


def parse_mtl(mtl: Path) -> dict[str, MaterialSource]:
    """newmtl name -> MaterialSource, in file order."""
    out: dict[str, MaterialSource] = {}
    cur = None
    note_read(mtl)
    for ln in mtl.read_text(errors="replace").splitlines():
        parts = ln.strip().split(None, 1)
        if not parts or parts[0].startswith("#"):
            continue
        key, rest = parts[0].lower(), (parts[1].strip() if len(parts) > 1 else "")
        if key == "newmtl":
            cur = out.setdefault(rest or f"material_{len(out)}", MaterialSource(rest or f"material_{len(out)}"))
            continue
        if cur is None or not rest:
            continue
        try:
            if key in ("norm", "map_kd", "map_bump", "bump"):
                name, opts = parse_texture_statement(rest)
                tex = _texture_file(mtl, name) if name else None
                if tex is None:
                    continue
                if key == "norm":
                    cur.normal_map = tex
                elif key == "map_kd":
                    cur.base_color_map = tex
                else:
                    cur.height_map = tex
                    cur.bump_multiplier = float(opts.get("-bm", ["1"])[0]) if opts.get("-bm") else 1.0
            elif key in ("kd", "ks"):
                vals = [float(x) for x in rest.split()[:3]]
                if not all(np.isfinite(v) and v >= 0 for v in vals):
                    raise ValueError(f"{key} must be finite and >= 0")
                setattr(cur, key, float(np.mean(vals)))
            elif key == "ns":
                ns = float(rest.split()[0])
                if not (np.isfinite(ns) and ns > 0):  # pow(0, 0) is undefined in GLSL
                    raise ValueError(f"Ns must be positive, got {ns}")
                cur.shininess = ns
        except ValueError:
            log.warning("%s: cannot read %r; ignoring it", mtl, ln.strip())
    return out


def _obj_materials(obj_path: Path, fast=None) -> tuple[dict[str, MaterialSource], list[str]]:
    """Every material of the OBJ's MTL files, and the order of its `usemtl` statements
    (from the fast reader's ObjFile when given: it has read the statements already)."""
    found: dict[str, MaterialSource] = {}
    lines = [] if fast is not None else obj_path.read_text(errors="replace").splitlines()
    used: list[str] = [] if fast is None else list(fast.used)
    for ln in lines:
        if ln.startswith("usemtl "):
            name = ln.split(None, 1)[1].strip()
            if name not in used:
                used.append(name)
    libs = [ln.split(None, 1)[1].strip() for ln in lines if ln.startswith("mtllib ") and len(ln.split()) >= 2]
    for lib in libs if fast is None else fast.mtllibs:
        mtl = obj_path.parent / lib
        if not mtl.is_file():
            log.warning("%s: material library %s not found; rendering without it", obj_path, mtl)
            continue
        for name, mat in parse_mtl(mtl).items():
            found.setdefault(name, mat)
    return found, used


# -- trimesh formats -----------------------------------------------------------------------
def _geometries(loaded):
    """(trimesh.Trimesh, 4x4 world transform) pairs, node transforms applied for a Scene."""
    import trimesh

    if isinstance(loaded, trimesh.Trimesh):
        return [(loaded, np.eye(4))]
    if isinstance(loaded, trimesh.Scene):
        out = []
        for node in loaded.graph.nodes_geometry:
            transform, geom_name = loaded.graph[node]
            geom = loaded.geometry[geom_name]
            if isinstance(geom, trimesh.Trimesh):
                out.append((geom, np.asarray(transform, dtype=np.float64)))
        return out
    return []


def _to_mesh(tm, transform, name: str) -> Mesh:
    uv = getattr(tm.visual, "uv", None)
    if uv is None or len(uv) != len(tm.vertices):
        raise InputError(name, "mesh has no UV coordinates (normal mapping needs them)")
    if len(tm.faces) == 0:
        raise InputError(name, "mesh has no faces")
    pos = np.asarray(tm.vertices, dtype=np.float64)
    if not np.isfinite(pos).all():
        raise InputError(name, "NaN or Inf in vertex positions")
    if "vertex_normals" in tm._cache:  # from the file
        normals = np.asarray(tm.vertex_normals, dtype=np.float64)
    else:  # trimesh's formula, vectorised: its own falls back to a Python loop without scipy
        normals = angle_weighted_normals(pos, np.asarray(tm.faces))
    mesh = Mesh(pos, normals, np.asarray(uv, dtype=np.float64), np.asarray(tm.faces), None, name)
    return mesh if np.allclose(transform, np.eye(4)) else mesh.transformed(transform)


def _check_ply_indices(loaded, p: Path) -> None:
    """PLY has no relative indices, but trimesh wraps a negative one Python-style (-1 = the
    last vertex) and loads the file; reject it, as an index past the end is (hard case 11)."""
    raw = (getattr(loaded, "metadata", None) or {}).get("_ply_raw") or {}
    faces, nv = raw.get("face", {}).get("data", {}), raw.get("vertex", {}).get("length")
    # ASCII PLY gives a dict of arrays, binary PLY one structured array (count f0, indices f1)
    names = faces.dtype.names or () if isinstance(faces, np.ndarray) else tuple(faces)
    for key in ("vertex_indices", "vertex_index"):
        if key in names and nv is not None:
            arr = faces[key]
            if arr.dtype.names:
                arr = arr[arr.dtype.names[-1]]
            idx = np.concatenate([np.ravel(f) for f in arr]) if arr.dtype == object else np.ravel(arr)
            bad = idx[(idx < 0) | (idx >= nv)]
            if bad.size:
                raise InputError(p, f"face index {int(bad[0])} out of range for {nv} vertices")


def _load_trimesh(p: Path) -> MeshFile:
    fast = read_obj(p) if p.suffix.lower() == ".obj" else None  # None: a file left to trimesh
    if fast is not None:
        sources, used = _obj_materials(p, fast)
        parts = [(Mesh(o.positions, o.normals, o.uvs, o.indices, None, str(p)), o.material) for o in fast.parts]
        # a name the MTL does not define gets trimesh's default material name, as before
        return _mesh_file(p, [(m, n if n in sources else "material_0") for m, n in parts], sources, used)
    import trimesh

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            loaded = trimesh.load(p, process=False)  # maintain_order=True drops UVs in trimesh 4
    except IndexError as err:  # trimesh indexes the vertex arrays with the file's face indices
        raise InputError(p, f"a face index is out of range ({err})") from None
    except Exception as err:  # trimesh raises many kinds for a corrupt file
        raise InputError(p, f"cannot read mesh ({type(err).__name__}: {err})") from None
    _check_ply_indices(loaded, p)
    geoms = _geometries(loaded)
    if not geoms:
        raise InputError(p, "file holds no triangle mesh")
    sources, used = _obj_materials(p) if p.suffix.lower() == ".obj" else ({}, [])
    parts = []
    for tm, transform in geoms:
        try:
            mesh = _to_mesh(tm, transform, str(p))
        except InputError as err:
            raise InputError(p, err.problem) from None
        parts.append((mesh, getattr(getattr(tm.visual, "material", None), "name", None)))
    return _mesh_file(p, parts, sources, used)


def _mesh_file(p: Path, parts: list, sources: dict, used: list[str]) -> MeshFile:
    """(Mesh, material name) parts in `usemtl` order, merged, with their materials."""
    order = used + [n for n in sources if n not in used]
    keyed = [(order.index(name) if name in order else len(order), name, mesh) for mesh, name in parts]
    keyed.sort(key=lambda k: k[0])
    names = list(dict.fromkeys(name for _, name, _ in keyed))
    if len(names) == 1 and names[0] not in sources and sources:
        mats = [next(iter(sources.values()))]  # no usemtl (or an unknown one): the MTL's first
    else:
        mats = [sources.get(n) or MaterialSource(n or "material") for n in names]
    parts = []
    for _, name, mesh in keyed:
        if len(names) > 1:
            mesh.face_materials = np.full(len(mesh.indices), names.index(name), np.int64)
        parts.append(mesh)
    return MeshFile(merge(parts, str(p)), mats)


# -- glTF ---------------------------------------------------------------------------------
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


def _load_gltf(p: Path) -> MeshFile:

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
        sources.append(
            MaterialSource(
                m.name, m.normal_image, m.normal_scale, None, 1.0, m.base_color_image, base, double_sided=m.double_sided
            )
        )
    return MeshFile(merge(meshes, str(p)), sources)


def load_mesh_file(path) -> MeshFile:
    p = Path(path)
    if not p.is_file():
        raise InputError(p, "no such file" if not p.exists() else "not a file")
    if p.suffix.lower() not in MESH_SUFFIXES:
        raise InputError(
            p, f"unsupported mesh format {p.suffix or '(no suffix)'}; use one of {', '.join(sorted(MESH_SUFFIXES))}"
        )
    note_read(p)
    with Stage(f"reading {p.name}"):  # a line on a terminal if it takes over a second
        return _load_gltf(p) if p.suffix.lower() in (".glb", ".gltf") else _load_trimesh(p)


# -- materials ------------------------------------------------------------------------------
def _texels(source, label) -> np.ndarray:
    """A Path is read from disk; a PIL image (from a glTF) is converted in memory."""
    if isinstance(source, (str, Path)):
        return load_image(source)
    return image_to_array(source, label)


def looks_like_normal_map(texels: np.ndarray) -> bool:
    """True for an RGB image whose texels decode to unit vectors leaning towards +z, as a
    tangent-space normal map's do; a height map is grey (R = G = B) or arbitrary colour."""
    if texels.shape[2] < 3 or np.allclose(texels[..., 0], texels[..., 1], atol=1 / 255):
        return False
    n = 2.0 * texels[..., :3] - 1.0
    length = np.linalg.norm(n, axis=2)
    # 8-bit quantisation moves |n| by at most sqrt(3)/255; 0.1 also allows sloppy encoders
    return float(np.median(np.abs(length - 1.0))) < 0.1 and float(np.mean(n[..., 2])) > 0.5


def _decode_bump(src: MaterialSource, owner: str, strength: float, normal_y: str) -> np.ndarray:
    """An MTL bump map: a height map (Blinn 1978) unless it is plainly a normal map."""

    texels = load_image(src.height_map)  # read once: sniffed, then used as whichever it is
    if looks_like_normal_map(texels):
        log.warning(
            "%s: material %s: bump map %s holds a tangent-space normal map (as Blender's OBJ "
            "exporter writes); using it as one, -bm as its scale",
            owner,
            src.name,
            src.height_map,
        )
        return decode_normal_map(texels, src.height_map, src.bump_multiplier, normal_y == "up")
    return height_to_normal(height_from_texels(texels, src.height_map), strength * src.bump_multiplier).astype(
        np.float32
    )


def material_from(
    src: MaterialSource,
    owner: str,
    normal_map=None,
    normal_scale: float = 1.0,
    normal_y: str = "up",
    bump_strength: float | None = None,
) -> Material:
    """The decoded Material. `normal_map`, when given, is an already decoded (H, W, 3) map that
    replaces the file's; the file's normal map is scaled by normal_scale times its own scale."""

    mat = Material(name=src.name, double_sided=src.double_sided)
    if normal_map is not None:
        mat.normal_map = normal_map
    elif src.normal_map is not None:
        label = (
            src.normal_map
            if isinstance(src.normal_map, (str, Path))
            else f"{owner} (material {src.name!r}, embedded normal map)"
        )
        mat.normal_map = decode_normal_map(
            _texels(src.normal_map, label), label, normal_scale * src.normal_scale, normal_y == "up"
        )
    elif src.height_map is not None:
        mat.normal_map = _decode_bump(
            src, owner, DEFAULT_STRENGTH if bump_strength is None else bump_strength, normal_y
        )
    if src.base_color is not None:
        mat.base_color = src.base_color
    if src.base_color_map is not None:
        label = (
            src.base_color_map
            if isinstance(src.base_color_map, (str, Path))
            else f"{owner} (material {src.name!r}, embedded base colour)"
        )
        factor = np.asarray(src.base_color if src.base_color is not None else (1.0, 1.0, 1.0))  # glTF's factor
        base = srgb_to_linear(_texels(src.base_color_map, label)[:, :, :3]) * factor
        mat.base_color_map = base.astype(np.float32)
    for key in ("kd", "ks", "shininess"):
        if getattr(src, key) is not None:
            setattr(mat, key, getattr(src, key))
    return mat


def override_normal_map(
    normal_map=None,
    normal_scale: float = 1.0,
    normal_y: str = "up",
    height_map=None,
    bump_strength: float | None = None,
) -> np.ndarray | None:
    """--normal-map or --height-map decoded once, for every material of the scene."""
    if normal_map is not None and height_map is not None:
        raise InputError("--height-map", "give either --normal-map or --height-map, not both")
    if normal_map is not None:
        return decode_normal_map(load_image(normal_map), normal_map, normal_scale, normal_y == "up")
    if height_map is not None:
        strength = DEFAULT_STRENGTH if bump_strength is None else bump_strength
        return height_to_normal(load_height(height_map), strength).astype(np.float32)
    return None


def scene_from_file(
    path,
    normal_map=None,
    normal_scale: float = 1.0,
    normal_y: str = "up",
    name: str | None = None,
    height_map=None,
    bump_strength: float | None = None,
) -> Scene:
    mf = load_mesh_file(path)
    override = override_normal_map(normal_map, normal_scale, normal_y, height_map, bump_strength)
    mats = [material_from(src, mf.mesh.name, override, normal_scale, normal_y, bump_strength) for src in mf.materials]
    if all(m.normal_map is None for m in mats):
        log.warning("%s: no normal map; shading with the geometric normals only", mf.mesh.name)
    return Scene(mf.mesh, mats[0], name=name or Path(path).stem, extra_materials=tuple(mats[1:]))
