"""What a glTF material's textures and alpha ask of the renderer beyond an image: the
KHR_texture_transform of each textureInfo, alphaMode, and the extensions a file uses.

KHR_texture_transform (ratified): uv' = T(offset) R(rotation) S(scale) uv, in glTF's UV space
(v down the image). The rotation's direction is the one the extension's own example fixes
("offset [0, 1], rotation pi/2, scale 0.5 reads the lower-left quadrant, rotated clockwise"):
u' = cos r u + sin r v, v' = -sin r u + cos r v. texture_transform() gives the 3x3 affine
matrix, applied to the UVs on the CPU (gltf/mesh.py), so the GL path and the float64
reference read the same coordinates.
"""

from __future__ import annotations

import logging

import numpy as np

from polarbump_gl.formats.gltf.converters import unsupported

log = logging.getLogger("polarbump_gl")

TEXTURE_TRANSFORM = "KHR_texture_transform"
# Extensions read here, so a file may require them.
SUPPORTED = {
    "KHR_mesh_quantization",
    TEXTURE_TRANSFORM,
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_draco_mesh_compression",  # formats/gltf/draco.py
}
# Extensions whose data this renderer has no use for whether read or not: they change PBR
# terms, lights, animation or metadata, never the geometry, the normal or base-colour map,
# their coordinates or alpha. Any other unsupported extension in extensionsUsed is named in
# a warning: it may change what the renderer reads.
NO_EFFECT = {
    "KHR_materials_anisotropy",
    "KHR_materials_clearcoat",
    "KHR_materials_dispersion",
    "KHR_materials_ior",
    "KHR_materials_iridescence",
    "KHR_materials_sheen",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_variants",
    "KHR_materials_volume",
    "KHR_animation_pointer",
    "KHR_xmp_json_ld",
    "EXT_lights_image_based",
}
ALPHA_MODES = ("OPAQUE", "MASK", "BLEND")


def check_extensions(reader) -> None:
    """Refuse a required extension that is not read; warn once per file about each used one
    that is neither read nor without effect here."""
    doc = reader.doc
    required = reader.list_(doc.get("extensionsRequired", []), "extensionsRequired")
    for ext in required:
        if ext not in SUPPORTED:
            reader.fail(unsupported(ext, reader.path))  # with the converting command, where one is known
    used = reader.list_(doc.get("extensionsUsed", []), "extensionsUsed")
    ignored = [str(e) for e in used if e not in SUPPORTED and e not in NO_EFFECT]
    if ignored:
        log.warning(
            "%s: uses %s, not supported here; rendering without %s",
            reader.path,
            ", ".join(ignored),
            "it" if len(ignored) == 1 else "them",
        )


def transform_matrix(offset=(0.0, 0.0), rotation: float = 0.0, scale=(1.0, 1.0)) -> np.ndarray:
    """KHR_texture_transform's 3x3 affine matrix in glTF's UV space (module doc)."""
    c, s = np.cos(rotation), np.sin(rotation)
    t = np.array([[1.0, 0.0, offset[0]], [0.0, 1.0, offset[1]], [0.0, 0.0, 1.0]])
    r = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    return t @ r @ np.diag([scale[0], scale[1], 1.0])


_FLIP_V = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, 1.0]])  # v' = 1 - v, its own inverse


def in_our_uvs(matrix: np.ndarray) -> np.ndarray:
    """A glTF-space UV transform as it acts on our UVs (v' = 1 - v, gltf/reader.py's convention)."""
    return _FLIP_V @ matrix @ _FLIP_V


def texture_transform(reader, info: dict, what: str) -> tuple[np.ndarray, int | None]:
    """(3x3 matrix in glTF UV space, texCoord override or None) of a textureInfo."""
    ext = reader.dict_(info.get("extensions", {}), f"{what}Texture extensions").get(TEXTURE_TRANSFORM)
    if ext is None:
        return np.eye(3), None
    ext = reader.dict_(ext, f"{what}Texture {TEXTURE_TRANSFORM}")

    def pair(key, default):
        raw = reader.list_(ext.get(key, default), f"{what}Texture {TEXTURE_TRANSFORM} {key}")
        if len(raw) != 2:
            reader.fail(f"{what}Texture {TEXTURE_TRANSFORM} {key} must have 2 numbers")
        return [reader.float_(x, f"{what}Texture {TEXTURE_TRANSFORM} {key}") for x in raw]

    rotation = reader.float_(ext.get("rotation", 0.0), f"{what}Texture {TEXTURE_TRANSFORM} rotation")
    matrix = transform_matrix(pair("offset", [0.0, 0.0]), rotation, pair("scale", [1.0, 1.0]))
    if abs(np.linalg.det(matrix[:2, :2])) < 1e-12:
        reader.fail(f"{what}Texture {TEXTURE_TRANSFORM} scale is zero: the texture collapses to a line")
    tc = ext.get("texCoord")
    return matrix, None if tc is None else reader.int_(tc, f"{what}Texture {TEXTURE_TRANSFORM} texCoord", 0, 31)


# A sampler's wrapS / wrapT as the renderer's wrap modes. MIRRORED_REPEAT has no equivalent in
# moderngl's sampler state (repeat or clamp to edge only): it is drawn as REPEAT, with a warning.
_WRAP = {10497: "repeat", 33071: "clamp", 33648: "repeat"}
MIRRORED_REPEAT = 33648


def sampler_wrap(reader, tex: dict, what: str) -> tuple[str, str]:
    """(u, v) wrap modes of a texture's sampler; a texture without one repeats (the spec's default)."""
    if "sampler" not in tex:
        return ("repeat", "repeat")
    index = tex["sampler"]
    sampler = reader.item("samplers", index, f"{what} texture sampler")
    codes = [sampler.get(key, 10497) for key in ("wrapS", "wrapT")]
    if MIRRORED_REPEAT in codes and index not in reader.warned_samplers:
        reader.warned_samplers.add(index)
        log.warning("%s: sampler %d: MIRRORED_REPEAT is drawn as REPEAT (not supported here)", reader.path, index)
    return (_WRAP[codes[0]], _WRAP[codes[1]])


def alpha_mode(reader, mat: dict, index: int, name: str) -> float | None:
    """The alphaCutoff of a MASK material; None for OPAQUE, and for BLEND, which is drawn
    opaque (there is no sorting of transparent faces here), with a warning."""
    mode = mat.get("alphaMode", "OPAQUE")
    if mode not in ALPHA_MODES:
        reader.fail(f"material {index}: alphaMode must be one of {', '.join(ALPHA_MODES)}, got {str(mode)[:40]}")
    if mode == "BLEND":
        log.warning("%s: material %s: alphaMode BLEND is rendered opaque (no blending here)", reader.path, name)
    if mode != "MASK":
        return None
    cutoff = reader.float_(mat.get("alphaCutoff", 0.5), f"material {index} alphaCutoff")
    if cutoff < 0:
        reader.fail(f"material {index}: alphaCutoff must be >= 0, got {cutoff}")
    return cutoff
