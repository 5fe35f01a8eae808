"""The command that turns a glTF file using an extension read nowhere here into one that is
read: meshopt-compressed buffers (no Python decoder but a pre-release) and KTX2 textures
(none without libktx). gltfpack reads meshopt input and writes it uncompressed since 0.21
(without -c; -noq also leaves the geometry unquantized); glTF-Transform's `copy` decodes
meshopt while reading and `ktxdecompress` writes KTX2 textures as PNG."""

from __future__ import annotations

CONVERTERS = {
    "EXT_meshopt_compression": "gltfpack -i FILE -o plain.glb -noq (gltfpack 0.21 or newer), or gltf-transform copy FILE plain.glb",
    "KHR_meshopt_compression": "gltfpack -i FILE -o plain.glb -noq (gltfpack 0.21 or newer), or gltf-transform copy FILE plain.glb",
    "KHR_texture_basisu": "gltf-transform ktxdecompress FILE plain.glb (KTX2 textures to PNG)",
}


def unsupported(ext: str, path) -> str:
    """The problem line for a file that requires `ext`: with the converting command where one is known."""
    command = CONVERTERS.get(ext)
    if command is None:
        return f"requires unsupported extension {ext}"
    return f"requires {ext}, which is not read here; convert it first: {command.replace('FILE', str(path))}"
