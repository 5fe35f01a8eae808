"""The glTF 2.0 JSON as the reader reads it, declared once (formats/schema.py).

Every key that container.py and reader.py read is here with its type, so a wrong type or a missing
required key is one line naming the key path (`m.gltf: accessors[2].count: expected a whole
number >= 1 and <= 4294967296, got 'x'`) before any buffer is read. What a declaration cannot
say stays in the reader: an index within its list, byte ranges within their buffer, a node cycle.
Keys the reader ignores (animations, skins, cameras, extras, extensions) are allowed unread.
"""

from __future__ import annotations

from polarbump_gl.formats.schema import ANY, BOOL, NUM, STR, Enum, Int, ListOf, MapOf, Obj, OneOf

COMPONENT_TYPES = (5120, 5121, 5122, 5123, 5125, 5126)
ACCESSOR_TYPES = ("SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4")  # MAT* refused by the reader in words
WRAP_MODES = (33071, 33648, 10497)  # CLAMP_TO_EDGE, MIRRORED_REPEAT, REPEAT
_INDEX = Int(0)
_TEXTURE_INFO = {"index": _INDEX, "texCoord?": Int(0, 31)}

GLTF = Obj(
    {
        "asset?": Obj({"version?": OneOf(STR, NUM)}),
        "extensionsRequired?": ListOf(STR),
        "buffers?": ListOf(Obj({"byteLength": Int(1), "uri?": STR})),
        "bufferViews?": ListOf(
            Obj({"buffer": _INDEX, "byteOffset?": Int(0), "byteLength": Int(1), "byteStride?": Int(4, 252)})
        ),
        "accessors?": ListOf(
            Obj(
                {
                    "componentType": Enum(COMPONENT_TYPES),
                    "type": Enum(ACCESSOR_TYPES),
                    "count": Int(1, 1 << 32),
                    "bufferView?": _INDEX,
                    "byteOffset?": Int(0),
                    "normalized?": BOOL,
                    "sparse?": ANY,  # refused by the reader in words
                }
            )
        ),
        "images?": ListOf(Obj({"uri?": STR, "bufferView?": _INDEX})),
        "textures?": ListOf(Obj({"source?": _INDEX, "sampler?": _INDEX})),
        "samplers?": ListOf(Obj({"wrapS?": Enum(WRAP_MODES), "wrapT?": Enum(WRAP_MODES)})),
        "materials?": ListOf(
            Obj(
                {
                    "name?": STR,
                    "doubleSided?": BOOL,
                    "pbrMetallicRoughness?": Obj(
                        {"baseColorFactor?": ListOf(NUM, 4), "baseColorTexture?": Obj(_TEXTURE_INFO)}
                    ),
                    "normalTexture?": Obj({**_TEXTURE_INFO, "scale?": NUM}),
                }
            )
        ),
        "nodes?": ListOf(
            Obj(
                {
                    "children?": ListOf(_INDEX),
                    "mesh?": _INDEX,
                    "matrix?": ListOf(NUM, 16),
                    "translation?": ListOf(NUM, 3),
                    "rotation?": ListOf(NUM, 4),
                    "scale?": ListOf(NUM, 3),
                }
            )
        ),
        "scenes?": ListOf(Obj({"nodes?": ListOf(_INDEX)})),
        "scene?": _INDEX,
        "meshes?": ListOf(
            Obj(
                {
                    "primitives": ListOf(
                        Obj(
                            {
                                "attributes": MapOf(_INDEX),
                                "indices?": _INDEX,
                                "material?": _INDEX,
                                "mode?": Int(0, 6),
                            }
                        )
                    )
                }
            )
        ),
    }
)
