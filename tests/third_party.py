"""The third-party assets in assets/third_party/ (each with its SOURCE.md), as the tests and
`python -m tests.make_goldens --third-party` see them: scenes, golden frames, method errors."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import numpy as np

from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.metrics import measure_methods

from .regress import GOLDEN_DIR

ASSET_DIR = Path(__file__).resolve().parent.parent / "assets" / "third_party"
ASSETS = {
    "TextureTransformTest": "TextureTransformTest/TextureTransformTest.gltf",
    "Barrel": "Barrel/barrel.glb",
    "NormalTangentMirrorTest": "NormalTangentMirrorTest/NormalTangentMirrorTest.gltf",
}
ERRORS_FILE = GOLDEN_DIR / "third_party_errors.json"
SIZE = (200, 150)


@cache
def scene(name: str):
    return scene_from_file(ASSET_DIR / ASSETS[name], name=name)


def golden_path(name: str) -> Path:
    return GOLDEN_DIR / f"third_party_{name}_tbn.png"


def golden_render(renderer, name: str) -> np.ndarray:
    """The user-facing path, as regress.golden_render: tbn, trilinear, sRGB 8-bit."""
    f = renderer.render(scene(name), "tbn", SIZE)
    return to_srgb8(f.color, f.mask)


def measure(renderer, name: str) -> dict:
    """{method: {"implementation": p99.9 and fraction within tolerance, "method": p99 and mean
    levels against reference tbn}} for every method on the asset."""
    out = {}
    for p in measure_methods(renderer, scene(name), list(METHODS), SIZE):
        impl, err = p.implementation["all"], p.error["all"]
        out[p.method.name] = {
            "implementation": {
                "p99_9_levels": round(impl["p99_9_levels"], 4),
                "fraction_within_tolerance": round(impl["fraction_within_tolerance"], 6),
            },
            "method": {"p99_levels": round(err["p99_levels"], 4), "mean_levels": round(err["mean_levels"], 4)},
        }
    return out


def load_errors() -> dict:
    return json.loads(ERRORS_FILE.read_text()) if ERRORS_FILE.exists() else {}
