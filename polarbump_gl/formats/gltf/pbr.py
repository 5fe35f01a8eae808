"""What the pbr shading model reads from a glTF file beyond the base colour and the normal map:
metallic-roughness, occlusion and emissive (glTF 2.0 section 3.9, with
KHR_materials_emissive_strength), and the KHR_lights_punctual lights on the nodes.

Each texture keeps its own texCoord, KHR_texture_transform and sampler (container.texture_image);
gltf/mesh.py decides which of the mesh's two coordinate sets it reads.
"""

from __future__ import annotations

import math

import numpy as np

from polarbump_gl.scene.light import KINDS, PunctualLight

LIGHTS = "KHR_lights_punctual"
EMISSIVE_STRENGTH = "KHR_materials_emissive_strength"
# material field -> the glTF textureInfo that fills it
TEXTURES = {
    "metallic_roughness_map": "metallicRoughness",
    "occlusion_map": "occlusion",
    "emissive_map": "emissive",
}


def _factor(reader, value, n: int, what: str, hi: float = 1.0) -> list[float]:
    raw = reader.list_(value, what) if n > 1 else [value]
    if len(raw) != n:
        reader.fail(f"{what} must have {n} numbers")
    out = [reader.float_(x, what) for x in raw]
    if not all(0.0 <= x <= hi for x in out):
        reader.fail(f"{what} must be in 0 .. {hi:g} (got {out})")
    return out


def read_pbr(reader, mat: dict, pbr: dict, index: int) -> dict:
    """{metallic, roughness, emissive, occlusion_strength, and per texture field:
    (image, texCoord, transform, wrap)} of material `index`."""
    what = f"material {index}"
    out: dict = {
        "metallic": _factor(reader, pbr.get("metallicFactor", 1.0), 1, f"{what} metallicFactor")[0],
        "roughness": _factor(reader, pbr.get("roughnessFactor", 1.0), 1, f"{what} roughnessFactor")[0],
    }
    emissive = np.array(_factor(reader, mat.get("emissiveFactor", [0, 0, 0]), 3, f"{what} emissiveFactor"))
    ext = reader.dict_(mat.get("extensions", {}), f"{what} extensions")
    if EMISSIVE_STRENGTH in ext:
        info = reader.dict_(ext[EMISSIVE_STRENGTH], f"{what} {EMISSIVE_STRENGTH}")
        strength = reader.float_(info.get("emissiveStrength", 1.0), f"{what} emissiveStrength")
        if not (math.isfinite(strength) and strength >= 0):
            reader.fail(f"{what}: emissiveStrength must be >= 0 (got {strength})")
        emissive = emissive * strength
    out["emissive"] = tuple(float(x) for x in emissive)
    occlusion = mat.get("occlusionTexture")
    out["occlusion_strength"] = (
        _factor(
            reader,
            reader.dict_(occlusion, f"{what} occlusionTexture").get("strength", 1.0),
            1,
            f"{what} occlusionTexture strength",
        )[0]
        if occlusion is not None
        else 1.0
    )
    infos = {
        "metallicRoughness": pbr.get("metallicRoughnessTexture"),
        "occlusion": occlusion,
        "emissive": mat.get("emissiveTexture"),
    }
    for field_name, key in TEXTURES.items():
        if infos[key] is not None:
            out[field_name] = reader.texture_image(infos[key], key)
    return out


def node_light(reader, node: dict, index: int, world: np.ndarray) -> PunctualLight | None:
    """The KHR_lights_punctual light on node `index` (world: its 4x4 world matrix), or None.
    A light shines down its node's -Z; position and direction ignore the node's scale."""
    ext = reader.dict_(node.get("extensions", {}), f"node {index} extensions")
    if LIGHTS not in ext:
        return None
    ref = reader.dict_(ext[LIGHTS], f"node {index} {LIGHTS}")
    lights = reader.list_(
        reader.dict_(reader.doc.get("extensions", {}), "extensions").get(LIGHTS, {}).get("lights", []),
        f"{LIGHTS} lights",
    )
    k = reader.int_(ref.get("light"), f"node {index} {LIGHTS} light", 0, max(len(lights) - 1, 0))
    if k >= len(lights):
        reader.fail(f"node {index}: {LIGHTS} light {k} does not exist ({len(lights)} defined)")
    li = reader.dict_(lights[k], f"{LIGHTS} light {k}")
    what = f"{LIGHTS} light {k}"
    kind = str(li.get("type", ""))
    if kind not in KINDS:
        reader.fail(f"{what}: type {kind!r} is not one of {', '.join(KINDS)}")
    colour = _factor(reader, li.get("color", [1, 1, 1]), 3, f"{what} color")
    intensity = reader.float_(li.get("intensity", 1.0), f"{what} intensity")
    rng = li.get("range")
    spot = reader.dict_(li.get("spot", {}), f"{what} spot")
    inner = reader.float_(spot.get("innerConeAngle", 0.0), f"{what} innerConeAngle")
    outer = reader.float_(spot.get("outerConeAngle", math.pi / 4), f"{what} outerConeAngle")
    direction = world[:3, :3] @ np.array([0.0, 0.0, -1.0])
    try:
        light = PunctualLight(
            kind,
            (colour[0], colour[1], colour[2]),
            intensity,
            position=world[:3, 3].copy(),
            direction=direction,
            range=None if rng is None else reader.float_(rng, f"{what} range"),
            inner_cone=inner if kind == "spot" else 0.0,
            outer_cone=outer if kind == "spot" else math.pi / 4,
        )
    except ValueError as err:
        reader.fail(f"{what}: {err}")  # NoReturn
    return light
