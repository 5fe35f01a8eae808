"""Khronos' NormalTangentMirrorTest (assets/third_party/, its SOURCE.md) under the pbr model:
its occlusion-roughness-metallic map read as glTF says (B = metallic, G = roughness, R =
occlusion), so its metal panel loses its diffuse term and its dielectric panel keeps it, and
the frame stays within the GL-vs-float64 bound."""

import pytest

from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.formats.maps.decode import base_color_linear
from polarbump_gl.metrics import TOLERANCE, error_stats
from polarbump_gl.reference import frame as reference
from polarbump_gl.reference import shading
from polarbump_gl.shading.pbr import kernels as pbr

from . import regress

pytestmark = pytest.mark.gl

MODEL = "assets/third_party/NormalTangentMirrorTest/NormalTangentMirrorTest.gltf"
SIZE = (160, 120)


@pytest.fixture(scope="module")
def scene():
    s = scene_from_file(MODEL)
    s.shading = "pbr"
    return s


def test_metal_panel_has_no_diffuse_term(renderer, scene):
    """The author's two panels, dielectric and metal, each about half the covered pixels: the
    metal's c_diff = (1 - metallic) C is zero, the dielectric's is its base colour."""
    s = reference.visible_surface(renderer, scene, SIZE, ("tangent",))
    base = shading.texture_bilinear(base_color_linear(scene.material), s.base_uv)
    m = pbr.shading_inputs(scene.material, s.uv, s.base_uv, base, shading.texture_bilinear)
    metal = m["metallic"] > 0.9
    dielectric = m["metallic"] < 0.1
    assert 0.3 < metal.mean() < 0.7 and 0.3 < dielectric.mean() < 0.7  # two panels of one size
    c_diff = m["base"] * (1.0 - m["metallic"])[:, None]
    assert c_diff[metal].max() < 0.1 * c_diff[dielectric].mean()  # metallic B > 0.9: diffuse below a tenth


def test_pbr_frame_is_within_the_bound(renderer, scene):
    gl = renderer.render(scene, "tbn", SIZE, "bilinear")
    ref = reference.render(renderer, scene, "tbn", SIZE)
    st = error_stats(gl, ref, TOLERANCE)
    assert st["interior"]["fraction_within_tolerance"] >= 0.999  # the 2/255 on 99.9 %


def test_pbr_golden_frame(renderer):
    regress.assert_golden(
        regress.pbr_model_render(renderer), regress.PBR_MODEL_GOLDEN, "python -m tests.make_goldens --third-party"
    )
