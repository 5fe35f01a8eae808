"""ShadowsSpot (assets/third_party/ShadowsSpot/, its SOURCE.md): a real file's KHR_lights_punctual
spot light. Its author made it for spot shadow maps, which this renderer does not draw (no
shadows); what it can show is the rest: one spot light 4.9 above a floor, shining down, lighting a
disc whose edge lies between the inner and outer cone angles the file gives, and nothing beyond."""

import math

import numpy as np
import pytest

from polarbump_gl.formats.loader import scene_from_file
from polarbump_gl.metrics import TOLERANCE, error_stats
from polarbump_gl.reference import frame as reference
from polarbump_gl.scene.camera import Camera

pytestmark = pytest.mark.gl

MODEL = "assets/third_party/ShadowsSpot/shadows-spot.gltf"
SIZE = (200, 200)
FLOOR_TOP = 0.1  # the floor: a unit cube scaled (5, 0.1, 5), its top face at y = 0.1


@pytest.fixture(scope="module")
def scene():
    s = scene_from_file(MODEL)
    s.shading = "pbr"
    # straight down onto the floor, so the whole spot disc is in view
    s.camera = Camera(eye=np.array([0.0, 20.0, 0.0]), target=np.zeros(3), up=np.array([0.0, 0.0, -1.0]))
    return s


def test_the_files_spot_light_is_read(scene):
    (light,) = scene.lights
    assert light.kind == "spot" and light.intensity == 1000.0 and light.range == 25.0
    # node "Light" at (0, 5, 0), its child turned -90 degrees about X: the light's -Z points down
    assert np.allclose(light.position, [0.0, 5.0, 0.0]) and np.allclose(light.direction, [0.0, -1.0, 0.0])
    assert (light.inner_cone, light.outer_cone) == pytest.approx((0.35342918, 0.39269909))


def test_the_spot_lights_a_disc_and_nothing_beyond_its_outer_cone(renderer, scene):
    frame = renderer.render(scene, "tbn-world", SIZE)
    s = reference.visible_surface(renderer, scene, SIZE)
    color = frame.color[s.mask].astype(np.float64)
    floor = np.abs(s.position[:, 1] - FLOOR_TOP) < 1e-4
    r = np.hypot(s.position[:, 0], s.position[:, 2])
    (light,) = scene.lights
    drop = light.position[1] - FLOOR_TOP
    inner, outer = drop * math.tan(light.inner_cone), drop * math.tan(light.outer_cone)  # 1.81, 2.03
    px = 10.0 / 0.6 / SIZE[0] * 2  # two pixels of floor, in world units (10 wide, ~60 % of the frame)
    beyond = floor & (r > outer + px)
    inside = floor & (r < inner - px)
    assert beyond.sum() > 1000 and inside.sum() > 200  # the floor around the sphere, both sides of the edge
    ambient = color[beyond].mean(axis=0)
    # beyond the outer cone only the constant ambient term is left: the same colour everywhere
    # (float32 rounding of one constant: 1e-6)
    assert np.abs(color[beyond] - ambient).max() < 1e-5
    # inside the inner cone the spot lights the floor at full strength: far above the ambient
    assert (color[inside].sum(axis=1) > 10 * ambient.sum()).all()


def test_the_frame_is_within_the_bound(renderer, scene):
    gl = renderer.render(scene, "tbn-world", SIZE, "bilinear")
    ref = reference.render(renderer, scene, "tbn-world", SIZE)
    st = error_stats(gl, ref, TOLERANCE)
    assert st["interior"]["fraction_within_tolerance"] >= 0.999  # the 2/255 on 99.9 %
