"""Materials from their sources: normal, height (bump) and base-colour maps decoded."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from polarbump_gl.errors import InputError
from polarbump_gl.formats.maps.decode import (
    as_rgb,
    decode_normal_map,
    image_to_array,
    load_image,
    load_texels8,
)
from polarbump_gl.formats.maps.height import DEFAULT_STRENGTH, height_from_texels, height_to_normal, load_height
from polarbump_gl.formats.maps.kind import (
    height_map_doubt,
    looks_like_height_map,
    looks_like_normal_map,
    normal_map_doubt,
)
from polarbump_gl.formats.obj.mtl import BUMP_KINDS
from polarbump_gl.formats.sources import MaterialSource
from polarbump_gl.formats.srgb import SRGB8_LINEAR, srgb_to_linear
from polarbump_gl.scene.material import Material

log = logging.getLogger("polarbump_gl")


def _texels(source, label) -> np.ndarray:
    """A Path is read from disk; a PIL image (from a glTF) is converted in memory."""
    if isinstance(source, (str, Path)):
        return load_image(source)
    return image_to_array(source, label)


def bump_kind(texels: np.ndarray, src: MaterialSource, owner: str, kind: str) -> str:
    """'normal' or 'height' for an MTL bump map: `kind` when it says, else sniffed; an RGB image
    that is neither grey nor a clear normal map is taken as height, with a warning. The tests are
    maps/kind.py's, the ones that warn about a map given as --normal-map or --height-map."""
    if kind not in BUMP_KINDS:
        raise InputError("--bump-kind", f"expected one of {', '.join(BUMP_KINDS)}, got {kind!r}")
    if kind != "auto":
        return kind
    if looks_like_height_map(texels):
        return "height"
    if looks_like_normal_map(texels):
        log.warning(
            "%s: material %s: bump map %s holds a tangent-space normal map (as Blender's OBJ "
            "exporter writes); using it as one, -bm as its scale",
            owner,
            src.name,
            src.height_map,
        )
        return "normal"
    log.warning(
        "%s: material %s: bump map %s is a colour image that is neither grey (a height map) nor a clear "
        "normal map; assumed a height map (the mean of R, G, B). If it is a normal map (a gamma-encoded "
        "one, say), pass --bump-kind normal, or write `map_Bump -pb_kind normal ...` or `norm ...` in the MTL",
        owner,
        src.name,
        src.height_map,
    )
    return "height"


def _decode_bump(src: MaterialSource, owner: str, strength: float, normal_y: str, kind: str | None) -> np.ndarray:
    """An MTL bump map: a height map (Blinn 1978) unless it is a normal map."""
    texels = load_image(src.height_map)  # read once: sniffed, then used as whichever it is
    if bump_kind(texels, src, owner, kind or src.bump_kind) == "normal":
        return decode_normal_map(texels, src.height_map, src.bump_multiplier, normal_y == "up")
    return height_to_normal(height_from_texels(texels, src.height_map), strength * src.bump_multiplier)  # float32


def _normal_map(source, label, scale: float, y_up: bool) -> np.ndarray:
    """An 8-bit map decoded from its stored bytes (per distinct texel when big), any other depth
    from its linear data: the same normals either way."""
    texels = load_texels8(source, label)
    if texels is None:
        texels = _texels(source, label)
    warn_if_doubtful(texels, label, "normal")
    return decode_normal_map(texels, label, scale, y_up)


def _base_color_map(src: MaterialSource, label) -> np.ndarray:
    """An 8-bit map with no factor stays sRGB-encoded uint8, for the GPU to decode (an sRGB
    texture); with a factor (glTF's baseColorFactor, an MTL's Kd) or more bits, float32 linear."""
    factor = np.asarray(src.base_color if src.base_color is not None else (1.0, 1.0, 1.0))
    texels = load_texels8(src.base_color_map, label)
    if texels is None:
        return (srgb_to_linear(as_rgb(_texels(src.base_color_map, label))) * factor).astype(np.float32)
    rgb = as_rgb(texels)
    if np.all(factor == 1.0):
        return np.ascontiguousarray(rgb)
    return (SRGB8_LINEAR[rgb] * factor).astype(np.float32)  # a table: no power per texel


def material_from(
    src: MaterialSource,
    owner: str,
    normal_map=None,
    normal_scale: float = 1.0,
    normal_y: str = "up",
    bump_strength: float | None = None,
    bump_kind: str | None = None,
) -> Material:
    """The decoded Material. `normal_map`, when given, is an already decoded (H, W, 3) map that
    replaces the file's; the file's normal map is scaled by normal_scale times its own scale.
    `bump_kind` (auto, height, normal) says what every MTL bump map holds; None: the MTL's."""
    mat = Material(name=src.name, double_sided=src.double_sided, base_wrap=src.base_wrap)
    if normal_map is not None:
        mat.normal_map = normal_map  # the user's own map: repeated, whatever the file's sampler said
    elif src.normal_map is not None:
        mat.normal_wrap = src.normal_wrap
        label = (
            src.normal_map
            if isinstance(src.normal_map, (str, Path))
            else f"{owner} (material {src.name!r}, embedded normal map)"
        )
        mat.normal_map = _normal_map(src.normal_map, label, normal_scale * src.normal_scale, normal_y == "up")
    elif src.height_map is not None:
        strength = DEFAULT_STRENGTH if bump_strength is None else bump_strength
        mat.normal_map = _decode_bump(src, owner, strength, normal_y, bump_kind)
    if src.base_color is not None:
        mat.base_color = src.base_color
    if src.base_color_map is not None:
        label = (
            src.base_color_map
            if isinstance(src.base_color_map, (str, Path))
            else f"{owner} (material {src.name!r}, embedded base colour)"
        )
        mat.base_color_map = _base_color_map(src, label)
    for key in ("kd", "ks", "shininess"):
        if getattr(src, key) is not None:
            setattr(mat, key, getattr(src, key))
    if src.pbr is not None:
        pbr_inputs(mat, src.pbr, owner)
    if src.alpha_cutoff is not None:
        mat.alpha_cutoff, mat.alpha = src.alpha_cutoff, src.alpha
        if src.alpha_map is not None:
            texels = _texels(src.alpha_map, f"{owner} (material {src.name!r}, base colour alpha)")
            if texels.shape[2] in (2, 4):  # L+A or RGBA: alpha is the last channel, linear
                mat.alpha_map = np.ascontiguousarray(texels[:, :, -1:], dtype=np.float32)
    return mat


def pbr_inputs(mat: Material, pbr: dict, owner: str) -> None:
    """The pbr model's factors and maps (formats/gltf/pbr.py read them) decoded into `mat`:
    metallic-roughness and occlusion are linear data, the emissive map sRGB colour."""
    # glTF's defaults where the file has no material (section 3.9.6: the default material)
    mat.metallic, mat.roughness = pbr.get("metallic", 1.0), pbr.get("roughness", 1.0)
    mat.emissive, mat.occlusion_strength = pbr.get("emissive", (0.0, 0.0, 0.0)), pbr.get("occlusion_strength", 1.0)
    mat.pbr_uv = dict(pbr.get("uv", {}))
    for field_name in ("metallic_roughness_map", "occlusion_map", "emissive_map"):
        if field_name not in pbr or pbr[field_name][0] is None:
            continue
        image, _, _, wrap = pbr[field_name]
        texels = as_rgb(_texels(image, f"{owner} (material {mat.name!r}, {field_name.replace('_', ' ')})"))
        if field_name == "emissive_map":
            texels = srgb_to_linear(texels)
        setattr(
            mat,
            field_name,
            np.ascontiguousarray(texels[:, :, :1] if field_name == "occlusion_map" else texels, dtype=np.float32),
        )
        mat.pbr_wrap[field_name] = wrap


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
        texels = load_image(normal_map)
        warn_if_doubtful(texels, normal_map, "normal")
        return decode_normal_map(texels, normal_map, normal_scale, normal_y == "up")
    if height_map is not None:
        strength = DEFAULT_STRENGTH if bump_strength is None else bump_strength
        return height_to_normal(load_height(height_map, warn_if_doubtful), strength)  # float32
    return None


def warn_if_doubtful(texels: np.ndarray, label, kind: str) -> None:
    """A warning when a map given as `kind` ('normal', 'height') does not look like one."""
    doubt = (normal_map_doubt if kind == "normal" else height_map_doubt)(texels)
    if doubt:
        log.warning("%s: given as a %s map, but %s", label, kind, doubt)
