"""What the regression tests and `python -m tests.make_goldens` share: scenes, sizes, measures."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from polarbump_gl.builtin.lit_scenes import lit_scene
from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.formats.output.frame import save_png, to_srgb8
from polarbump_gl.formats.output.heatmap import heatmap
from polarbump_gl.metrics import measure_pair, pixel_error

GOLDEN_DIR = Path(__file__).resolve().parent / "goldens"
BOUNDS_FILE = GOLDEN_DIR / "method_bounds.json"
FAILURE_DIR = Path(__file__).resolve().parent.parent / "test-failures"
SIZE = (160, 120)
SCENES = ["default", "sphere-equator", "sphere-pole", "plane", "torus", "mirrored", "tangents"]
# the paper's two methods, and the baselines users run and the correct polar method against them
GOLDEN_METHODS = ("tbn", "polar", "tbn-world", "tbn-vertex", "polar-world")
GOLDEN_CASES = [(s, m) for s in ("default", "sphere-pole", "torus", "mirrored") for m in GOLDEN_METHODS]

# Scenes under punctual lights (builtin/lit_scenes.py), named BASE-SHADING-COUNT: every method
# under pbr with 1, 3 and 8 lights of all three kinds, and Blinn-Phong under the same lights
LIT_SCENES = [
    f"{b}-{sh}-{n}" for b, sh in (("default", "pbr"), ("torus", "pbr"), ("torus", "blinn-phong")) for n in (1, 3, 8)
]

# golden frames under punctual lights: both models, a tangent-space and two world-space methods
LIT_GOLDEN_CASES = [
    (s, m)
    for s in ("default-pbr-3", "torus-pbr-8", "torus-blinn-phong-3")
    for m in ("tbn", "tbn-world", "polar-world-lean")
]
# Khronos' NormalTangentMirrorTest under pbr (its ORM map), tests/test_pbr_khronos.py
PBR_MODEL = (
    Path(__file__).resolve().parent.parent / "assets/third_party/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf"
)
PBR_MODEL_GOLDEN = GOLDEN_DIR / "third_party_NormalTangentMirrorTest_pbr_tbn.png"


# Khronos' BoomBox (CC0) from its front, where the emissive PLAY button is: tests/test_pbr_boombox.py
BOOMBOX = Path(__file__).resolve().parent.parent / "assets/third_party/BoomBox/BoomBox.gltf"
BOOMBOX_GOLDEN = GOLDEN_DIR / "third_party_BoomBox_pbr_tbn.png"


def boombox_scene():
    """The front (-Z) three-quarter on, a key light up and to the left and a point light near
    the lens; the model is 2 cm across, so the point light's intensity is in millicandela."""
    from polarbump_gl.formats.loader import scene_from_file
    from polarbump_gl.scene.camera import Camera
    from polarbump_gl.scene.light import PunctualLight

    s = scene_from_file(BOOMBOX)
    s.shading = "pbr"
    s.camera = Camera(np.array([0.02, 0.01, -0.045]), s.camera.target)
    s.lights = (
        PunctualLight("directional", intensity=2.0, direction=np.array([1.0, -1.0, 1.0])),
        PunctualLight("point", intensity=0.02, position=np.array([0.05, 0.05, -0.08])),
    )
    return s


def boombox_render(renderer) -> np.ndarray:
    f = renderer.render(boombox_scene(), "tbn", SIZE)
    return to_srgb8(f.color, f.mask)


def assert_golden(got: np.ndarray, golden: Path, regenerate: str = "python -m tests.make_goldens") -> None:
    """An 8-bit sRGB frame against its committed golden PNG. A float32 difference too small to
    matter can still flip a rounding, so 1 level is noise; 2 levels on 99.9 % of pixels and a hard
    cap of 8 catch any change in the GL path (a changed formula moves hundreds of pixels by tens)."""
    from PIL import Image

    want = np.asarray(Image.open(golden).convert("RGB")).astype(int)
    diff = np.abs(got.astype(int) - want).max(axis=2)
    assert np.mean(diff <= 2) >= 0.999 and diff.max() <= 8, (
        f"GL frame moved from {golden.name} (max {diff.max()} levels); if deliberate, regenerate with {regenerate}"
    )


def pbr_model_render(renderer) -> np.ndarray:
    from polarbump_gl.formats.loader import scene_from_file

    s = scene_from_file(PBR_MODEL)
    s.shading = "pbr"
    f = renderer.render(s, "tbn", SIZE)
    return to_srgb8(f.color, f.mask)


_scene_cache: dict = {}


def scene(name: str):
    if name not in _scene_cache:
        if name in LIT_SCENES:
            base, count = name.split("-", 1)[0], int(name.rsplit("-", 1)[1])
            _scene_cache[name] = lit_scene(base, count, name[len(base) + 1 : name.rindex("-")])
        else:
            _scene_cache[name] = builtin_scene(name)
    return _scene_cache[name]


def lights_fit(scene_name: str, method) -> bool:
    """A vertex-lit method interpolates one directional light: it draws only the 1-light scenes."""
    return not (method.has("vertex-lit") and scene(scene_name).vertex_light_direction() is None)


def measure(renderer, scene_name: str, method: str) -> dict:
    """Implementation and method error of GL `method` on a scene: metrics.measure_pair's figures."""
    p = measure_pair(renderer, scene(scene_name), method, SIZE)
    return {"implementation": p.implementation, "method": p.error, "frames": (p.gl, p.ref, p.ref_tbn)}


def measured_cache(renderer):
    """measure(renderer, scene, method), each pair measured once per test module (its fixture)."""
    cache: dict = {}

    def get(scene_name: str, method: str) -> dict:
        if (scene_name, method) not in cache:
            cache[(scene_name, method)] = measure(renderer, scene_name, method)
        return cache[(scene_name, method)]

    return get


# Margin on a committed, measured figure: the measurement is deterministic on one machine; 10 %
# plus 0.25 of a level absorbs llvmpipe differences between CPUs (vector width changes the
# float32 rounding of interpolation) while a real regression, a level or more, still fails.
def allowed(recorded: float) -> float:
    return recorded * 1.10 + 0.25


def golden_path(scene_name: str, method: str) -> Path:
    return GOLDEN_DIR / f"{scene_name}_{method}.png"


def golden_render(renderer, scene_name: str, method: str) -> np.ndarray:
    """The user-facing path: trilinear filtering, sRGB 8-bit, default background."""
    f = renderer.render(scene(scene_name), method, SIZE)
    return to_srgb8(f.color, f.mask)


def load_bounds() -> dict:
    return json.loads(BOUNDS_FILE.read_text()) if BOUNDS_FILE.exists() else {}


def dump_failure(test_name: str, gl, ref) -> Path:
    """GL frame, reference and diff heatmap of a failing comparison, for the assertion message."""
    folder = FAILURE_DIR / re.sub(r"[^\w.-]+", "_", test_name)
    folder.mkdir(parents=True, exist_ok=True)
    save_png(folder / "gl.png", to_srgb8(gl.color, gl.mask))
    save_png(folder / "reference.png", to_srgb8(ref.color, ref.mask))
    err = pixel_error(gl, ref) * 255
    save_png(folder / "diff.png", heatmap(err, gl.mask, max(float(err.max()), 1.0), test_name[:40]))
    return folder
