"""Khronos' BoomBox (CC0, assets/third_party/BoomBox/SOURCE.md), a shipped PBR asset with all four
maps, shown as its author meant it: the PLAY button glows with every light off, its metal has no
diffuse term, its occlusion darkens the ambient light only, and the frame stays within the
GL-vs-float64 bound. It stands in for DamagedHelmet, whose licence chain is non-commercial."""

import numpy as np
import pytest

from polarbump_gl.formats.maps.decode import base_color_linear
from polarbump_gl.metrics import TOLERANCE, error_stats
from polarbump_gl.reference import frame as reference
from polarbump_gl.reference import shading
from polarbump_gl.scene.light import PunctualLight
from polarbump_gl.shading.pbr import kernels as pbr

from . import regress

pytestmark = pytest.mark.gl

SIZE = regress.SIZE


@pytest.fixture
def scene():
    return regress.boombox_scene()


def _inputs(renderer, scene):
    """The float64 shading inputs of every covered pixel, from the reference's visibility buffer."""
    s = reference.visible_surface(renderer, scene, SIZE, ("tangent",))
    base = shading.texture_bilinear(base_color_linear(scene.material), s.base_uv)
    return s, pbr.shading_inputs(scene.material, s.uv, s.base_uv, base, shading.texture_bilinear)


def test_its_four_maps_are_read(scene):
    mat = scene.material
    assert mat.metallic_roughness_map.shape[:2] == mat.occlusion_map.shape[:2] == (2048, 2048)  # one ORM image
    assert mat.emissive_map.shape[:2] == mat.normal_map.shape[:2] == (2048, 2048)
    assert mat.emissive == (1.0, 1.0, 1.0)  # emissiveFactor 1: the map is the emission


def test_the_play_button_glows_alone_with_every_light_off(renderer, scene):
    """Lights at zero and no ambient: only the emissive map shows. The glowing pixels are the
    button, blue as its map (B > G > R), 3 % to 30 % of the covered pixels from this view; all
    others are black; and the frame is the float64 reference's emission, pixel by pixel."""
    scene.lights = (PunctualLight(intensity=0.0),)
    scene.light.ambient = 0.0
    gl = renderer.render(scene, "tbn", SIZE, "bilinear")
    glow = gl.mask & (gl.color.max(axis=2) > 0.05)
    assert 0.03 < glow.sum() / gl.mask.sum() < 0.3  # measured 0.071
    r, g, b = gl.color[glow].mean(axis=0)
    assert b > g > r and b > 0.5  # the button's cyan-blue, bright
    dark = gl.mask & ~glow
    # black but where the JPEG's ringing and GL_LINEAR leave the button's edge a little light
    assert np.mean(gl.color[dark].max(axis=1) < 1 / 255) > 0.99  # measured 0.997
    _, m = _inputs(renderer, scene)
    # GL's float32 GL_LINEAR texel against float64: measured 0.077 levels at most
    np.testing.assert_allclose(gl.color[gl.mask], m["emissive"], atol=2 / 255)


def test_its_metal_has_no_diffuse_term(renderer, scene):
    """Where metallic B > 0.9 (the trim, the antenna) the diffuse colour c_diff = (1 - metallic) C
    keeps under a tenth of the base colour, where the dielectric plastic keeps all of it."""
    _, m = _inputs(renderer, scene)
    metal, dielectric = m["metallic"] > 0.9, m["metallic"] < 0.1
    assert metal.mean() > 0.01 and dielectric.mean() > 0.5  # measured 0.023 (77 pixels) and 0.92
    c_diff = m["base"] * (1.0 - m["metallic"])[:, None]
    assert (c_diff[metal] <= 0.1 * m["base"][metal] + 1e-12).all()
    np.testing.assert_allclose(c_diff[dielectric], m["base"][dielectric] * (1 - m["metallic"][dielectric])[:, None])
    assert (c_diff[dielectric] >= 0.9 * m["base"][dielectric]).all()


def test_occlusion_darkens_only_the_ambient(renderer, scene):
    """Under ambient light alone (emission off), occlusion strength 1 against 0 darkens each pixel
    by its occlusion texel; under the direct lights alone the strength changes nothing."""
    scene.material.emissive = (0.0, 0.0, 0.0)
    lights = scene.lights

    def frame(strength, ambient, direct):
        scene.material.occlusion_strength = strength
        scene.light.ambient = ambient
        scene.lights = lights if direct else (PunctualLight(intensity=0.0),)
        return renderer.render(scene, "tbn", SIZE, "bilinear").color

    without, with_ao = frame(0.0, 1.0, False), frame(1.0, 1.0, False)
    s, m = _inputs(renderer, scene)  # at strength 1: m["ao"] is the texel
    lit = without[s.mask].max(axis=1) > 0.05
    ratio = with_ao[s.mask][lit] / np.maximum(without[s.mask][lit], 1e-6)
    assert np.mean(m["ao"][lit] < 0.8) > 0.05  # the crevices are there: measured 0.17
    # the ratio is the texel (float frames, float32 GL against float64): measured 0.0002 at most
    np.testing.assert_allclose(ratio.max(axis=1), m["ao"][lit], atol=0.005)
    np.testing.assert_array_equal(frame(1.0, 0.0, True), frame(0.0, 0.0, True))


@pytest.mark.parametrize("method", ["tbn", "tbn-world", "polar-world-lean"])
def test_pbr_frame_is_within_the_bound(renderer, scene, method):
    gl = renderer.render(scene, method, SIZE, "bilinear")
    ref = reference.render(renderer, scene, method, SIZE)
    st = error_stats(gl, ref, TOLERANCE)
    assert st["interior"]["fraction_within_tolerance"] >= 0.999  # the 2/255 on 99.9 %


def test_golden_frame(renderer):
    regress.assert_golden(
        regress.boombox_render(renderer), regress.BOOMBOX_GOLDEN, "python -m tests.make_goldens --third-party"
    )
