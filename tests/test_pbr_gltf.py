"""glTF metallic-roughness as its author means it: the factors and maps read (formats/gltf/pbr.py),
KHR_lights_punctual on its nodes, KHR_materials_emissive_strength, drawn by the pbr model within
the GL-vs-float64 bound, emission alone with every light off, and a metal's diffuse term gone."""

import base64
import io
import json
import math

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.metrics import TOLERANCE, error_stats
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.light import PunctualLight
from polarbump_gl.shading.pbr import kernels as pbr

from .cli_run import run_cli

pytestmark = pytest.mark.gl


def _png_uri(rgb: np.ndarray) -> str:
    buf = io.BytesIO()
    Image.fromarray(rgb.astype(np.uint8)).save(buf, format="PNG")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def write_quad(path, metal_left=True, lights=True, emissive_strength=4.0):
    """A unit quad in z = 0 facing +z, uv = (x, y). Its metallicRoughness map: left half metal
    (B = 255), right half dielectric, roughness G = 128 everywhere; emissive map: a red square
    in the top-right quarter of the image; occlusion R = 128 (half) on the bottom half of the image."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
    nrm = np.tile(np.array([0, 0, 1], np.float32), (4, 1))
    uv = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32)  # glTF's v runs down the image
    idx = np.array([0, 1, 2, 0, 2, 3], np.uint16)
    blob = pos.tobytes() + nrm.tobytes() + uv.tobytes() + idx.tobytes()
    mr = np.zeros((16, 16, 3))
    mr[:, :, 1] = 128
    mr[:, :8, 2] = 255 if metal_left else 0
    em = np.zeros((16, 16, 3))
    em[:8, 8:, 0] = 255
    occ = np.full((16, 16, 3), 255.0)
    occ[8:, :, 0] = 128
    views = [(0, 48), (48, 48), (96, 32), (128, 12)]
    doc = {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
        "buffers": [
            {"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}
        ],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": n} for o, n in views],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "images": [{"uri": _png_uri(mr)}, {"uri": _png_uri(em)}, {"uri": _png_uri(occ)}],
        "textures": [{"source": 0}, {"source": 1}, {"source": 2}],
        "materials": [
            {
                "pbrMetallicRoughness": {
                    "baseColorFactor": [0.8, 0.8, 0.8, 1],
                    "metallicFactor": 1.0,
                    "roughnessFactor": 0.5,
                    "metallicRoughnessTexture": {"index": 0},
                },
                "emissiveFactor": [0.25, 0.5, 1.0],
                "emissiveTexture": {"index": 1},
                "occlusionTexture": {"index": 2, "strength": 0.5},
                "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": emissive_strength}},
            }
        ],
        "meshes": [
            {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}
        ],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }
    if lights:
        doc["extensions"] = {
            "KHR_lights_punctual": {
                "lights": [
                    {"type": "point", "color": [1, 0.5, 0.25], "intensity": 3.0, "range": 10.0},
                    {"type": "spot", "intensity": 5.0, "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.7}},
                ]
            }
        }
        # the spot light sits at (0.5, 0.5, 2) and shines down -Z onto the quad; the point light at (2, 1, 1)
        doc["nodes"] += [
            {"translation": [2, 1, 1], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"translation": [0.5, 0.5, 2], "extensions": {"KHR_lights_punctual": {"light": 1}}},
        ]
        doc["scenes"][0]["nodes"] += [1, 2]
    path.write_text(json.dumps(doc))
    return path


def _pbr_scene(tmp_path, **kw):
    scene = scene_from_file(write_quad(tmp_path / "quad.gltf", **kw))
    scene.shading = "pbr"
    scene.camera = type(scene.camera)(
        np.array([0.5, 0.5, 2.2]), np.array([0.5, 0.5, 0.0]), np.array([0.0, 1.0, 0.0]), 40.0
    )
    return scene


def test_factors_maps_and_lights_are_read(tmp_path):
    scene = _pbr_scene(tmp_path)
    mat = scene.material
    assert (mat.metallic, mat.roughness, mat.occlusion_strength) == (1.0, 0.5, 0.5)
    assert mat.emissive == (1.0, 2.0, 4.0)  # emissiveFactor times emissiveStrength 4
    assert mat.metallic_roughness_map.shape == (16, 16, 3) and mat.occlusion_map.shape == (16, 16, 1)
    assert mat.emissive_map[0, 15, 0] == pytest.approx(1.0) and mat.emissive_map[15, 0, 0] == 0.0  # sRGB 255 -> 1
    point, spot = scene.lights
    assert point.kind == "point" and point.range == 10.0 and point.color == (1.0, 0.5, 0.25)
    np.testing.assert_array_equal(point.position, [2, 1, 1])
    np.testing.assert_allclose(spot.direction, [0, 0, -1])  # the node's -Z
    assert (spot.inner_cone, spot.outer_cone) == (0.3, 0.7)


def test_pbr_frame_is_within_the_bound_of_its_reference(renderer, tmp_path):
    scene = _pbr_scene(tmp_path)
    for method in ("tbn", "tbn-world", "polar-world-lean", "polar"):
        gl = renderer.render(scene, method, (96, 96), "bilinear")
        ref = reference.render(renderer, scene, method, (96, 96))
        st = error_stats(gl, ref, TOLERANCE)
        assert st["all"]["fraction_within_tolerance"] >= 0.999, method  # the 2/255 on 99.9 %


def test_emission_alone_with_every_light_off(renderer, tmp_path):
    """Lights at zero and no ambient: the frame is the emissive map times its factor and
    strength, red (0.25 x 4 = 1) in the emissive square and black elsewhere."""
    scene = _pbr_scene(tmp_path)
    scene.lights = (PunctualLight(intensity=0.0),)
    scene.light.ambient = 0.0
    frame = renderer.render(scene, "tbn", (96, 96), "bilinear")
    rows, cols = np.flatnonzero(frame.mask.any(1)), np.flatnonzero(frame.mask.any(0))
    (top, bottom), (left, right) = (rows[0], rows[-1] + 1), (cols[0], cols[-1] + 1)
    mid_r, mid_c, pad = (top + bottom) // 2, (left + right) // 2, 3  # pad: bilinear blends the square's edge
    # the emissive square is the image's top-right quarter: uv v runs up, the camera looks down -z
    inside = frame.color[top + pad : mid_r - pad, mid_c + pad : right - pad]
    outside = frame.color[mid_r + pad : bottom - pad, left + pad : mid_c - pad]
    np.testing.assert_allclose(inside.reshape(-1, 3).mean(0), [1.0, 0.0, 0.0], atol=1e-6)  # float32 texel 1.0
    assert outside.max() == 0.0


def test_a_metal_has_no_diffuse_term():
    """pbr.direct_term with L and V far from the mirror direction: the metal (metallic 1)
    reflects almost nothing (its specular tail), the dielectric its Lambert (1 - F) C / pi."""
    n = np.array([[0.0, 0.0, 1.0]] * 2)
    l = np.array([[math.sin(1.2), 0.0, math.cos(1.2)]] * 2)
    v = np.array([[math.sin(1.0), 0.0, math.cos(1.0)]] * 2)  # beside L: H is 1.1 rad off N, the mirror 2.2 rad off V
    h = (l + v) / np.linalg.norm(l + v, axis=1, keepdims=True)
    m = {
        "base": np.full((2, 3), 0.8),
        "metallic": np.array([1.0, 0.0]),
        "alpha": np.full(2, 0.3**2),
        "ao": np.ones(2),
        "emissive": np.zeros((2, 3)),
    }
    c = pbr.direct_term(n, l, h, v, m, np.ones((2, 3)))
    lambert = 0.8 / math.pi * math.cos(1.2)
    assert c[1, 0] > 0.8 * lambert  # the dielectric: Lambert, less (1 - F) with F ~ 0.04 here, plus a little specular
    # the metal: no diffuse; GGX at 1.1 rad with alpha 0.09 is 0.004 of its own, 1.6 % of the Lambert term
    assert c[0, 0] < 0.03 * lambert


def test_light_options_on_the_command_line(tmp_path, capsys):
    base = ["--scene", "torus", "--size", "64x48", "--method", "tbn"]
    code, _, err = run_cli(capsys, *base, "-o", tmp_path / "a.png", "--light", "spot:pos=0,0,1:dir=0,0,-1:inner=10")
    assert code == 0, err
    code, _, err = run_cli(capsys, *base, "-o", tmp_path / "b.png", *["--light=point:pos=0,1,2"] * 9)
    assert code == 2 and err.strip().endswith("--light: 9 lights; one pass draws at most 8 (--light)")
    code, _, err = run_cli(capsys, *base, "-o", tmp_path / "c.png", "--light", "point:pos=1,2")
    assert code == 2 and "point:pos=1,2': pos takes 3 finite numbers" in err and "Traceback" not in err


def test_batch_items_take_lights_and_shading(tmp_path):
    from polarbump_gl.cli.batch.plan import item_argv, item_parser

    argv = item_argv({"light": ["point:pos=1,2,3", "spot:pos=0,0,1:outer=30"], "shading": "pbr"}, tmp_path, tmp_path)
    assert argv == ["--light=point:pos=1,2,3", "--light=spot:pos=0,0,1:outer=30", "--shading=pbr"]
    args = item_parser().parse_args(argv)
    assert args.light == ["point:pos=1,2,3", "spot:pos=0,0,1:outer=30"] and args.shading == "pbr"
    assert item_argv({"light": "directional:dir=0,-1,0"}, tmp_path, tmp_path) == ["--light=directional:dir=0,-1,0"]


@pytest.mark.parametrize(
    "argv,model",
    [
        (["--mesh", "assets/example.glb"], "pbr"),
        (["--mesh", "assets/default.obj"], "blinn-phong"),
        (["--scene", "torus"], "blinn-phong"),
        ([], "blinn-phong"),  # the default run: assets/default.obj
        (["--mesh", "assets/example.glb", "--shading", "blinn-phong"], "blinn-phong"),
        (["--scene", "torus", "--shading", "pbr"], "pbr"),
    ],
)
def test_auto_shading_is_pbr_for_gltf_only(argv, model):
    from polarbump_gl.cli.options import build_render_parser
    from polarbump_gl.cli.scene_args import scene_from_args
    from polarbump_gl.resources import CHECKOUT_DIR

    argv = [str(CHECKOUT_DIR / a) if a.startswith("assets/") else a for a in argv]
    assert scene_from_args(build_render_parser().parse_args(argv)).shading == model
