"""The shading models, discovered: every folder under polarbump_gl/shading/ with a record.py
(its `MODEL`). `auto` picks pbr for glTF materials and blinn-phong for everything else."""

from __future__ import annotations

import difflib
import importlib
from pathlib import Path

import polarbump_gl.shading as _package
from polarbump_gl.errors import InputError
from polarbump_gl.shading.record import ShadingModel

ROOT = Path(_package.__file__).resolve().parent
GLTF_SUFFIXES = (".gltf", ".glb")


def discover() -> dict[str, ShadingModel]:
    models = [
        importlib.import_module(f"polarbump_gl.shading.{p.parent.name}.record").MODEL
        for p in sorted(ROOT.glob("*/record.py"))
    ]
    return {m.name: m for m in sorted(models, key=lambda m: m.order)}


MODELS: dict[str, ShadingModel] = discover()
CHOICES = (*MODELS, "auto")
_CHUNKS = {m.define: m.chunk for m in MODELS.values()}


def shading_chunk(defines: tuple[str, ...]) -> Path | None:
    """The GLSL file of the model whose SHADING_* define is among `defines`."""
    return next((_CHUNKS[d] for d in defines if d in _CHUNKS), None)


def get_model(name: str) -> ShadingModel:
    try:
        return MODELS[name]
    except KeyError:
        near = difflib.get_close_matches(name, list(CHOICES), n=1)
        hint = f"did you mean {near[0]}? " if near else ""
        raise InputError(
            "--shading", f"unknown shading model {name!r}; {hint}choose from {', '.join(CHOICES)}"
        ) from None


def resolve(choice: str, mesh_path: str | None) -> str:
    """`auto`: pbr for a glTF file's materials, blinn-phong for OBJ/MTL, PLY, STL, OFF and the
    built-in scenes (mesh_path None), so the paper's figures stay reproducible."""
    if choice != "auto":
        return get_model(choice).name
    return "pbr" if mesh_path is not None and Path(mesh_path).suffix.lower() in GLTF_SUFFIXES else "blinn-phong"
