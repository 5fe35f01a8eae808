"""Every method under both shading models and 1, 3 and 8 punctual lights of all three kinds
(builtin/lit_scenes.py), GL against the float64 reference, and against its committed bound."""

import numpy as np
import pytest

from polarbump_gl.builtin.lit_scenes import lit_scene
from polarbump_gl.errors import InputError
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene.light import MAX_LIGHTS, PunctualLight

from . import regress

pytestmark = pytest.mark.gl

BOUNDS = regress.load_bounds()
CASES = [(s, m) for s in regress.LIT_SCENES for m in METHODS if regress.lights_fit(s, METHODS[m])]


@pytest.fixture(scope="module")
def measured(renderer):
    return regress.measured_cache(renderer)


@pytest.mark.parametrize("scene_name,method", CASES)
def test_implementation_error_under_lights(measured, scene_name, method):
    st = measured(scene_name, method)["implementation"]
    # the bound: 2/255 on 99.9 % of covered pixels; the nearest-entry sine tables jump a
    # whole entry where a float32 angle and its float64 twin straddle a boundary: 0.5 % for them
    # (the reasoning in tests/test_reference.py::test_implementation_error)
    need = 0.995 if method.endswith("-nearest") else 0.999
    assert st["interior"]["fraction_within_tolerance"] >= need
    assert st["all"]["p99_9_levels"] <= regress.allowed(BOUNDS[scene_name][method]["implementation"]["p99_9_levels"])


@pytest.mark.parametrize("scene_name,method", CASES)
def test_method_error_under_lights_within_committed_bound(measured, scene_name, method):
    st = measured(scene_name, method)["method"]["all"]
    rec = BOUNDS[scene_name][method]["method"]
    assert st["p99_9_levels"] <= regress.allowed(rec["p99_9_levels"])
    assert st["mean_levels"] <= regress.allowed(rec["mean_levels"])


@pytest.mark.parametrize("count", [1, 3, 8])
def test_every_light_adds_light(renderer, count):
    """The last light contributes: the frame under `count` lights is brighter than under the
    same lights less the last one (none is silently dropped, the eighth included)."""
    size = (80, 60)
    scene = lit_scene("torus", count)
    fewer = scene.with_(lights=scene.lights[:-1] or (PunctualLight(intensity=0.0),))  # 1: ambient alone
    lit = renderer.render(scene, "tbn", size, "bilinear").color.sum()
    assert (
        lit > renderer.render(fewer, "tbn", size, "bilinear").color.sum() * 1.02
    )  # the last light carries about 1/count of the direct light, far above 2 %


def test_more_lights_than_one_pass_is_one_error():
    with pytest.raises(ValueError, match=f"^9 lights; one pass draws at most {MAX_LIGHTS} "):
        lit_scene("torus", 1).with_(lights=tuple(PunctualLight() for _ in range(9)))


@pytest.mark.parametrize("method", ["tbn-vertex", "polar-vertex"])
def test_vertex_lit_methods_refuse_other_lights(renderer, method):
    with pytest.raises(InputError, match=f"method {method} interpolates one directional light"):
        renderer.render(lit_scene("torus", 3), method, (40, 30))


def test_point_light_falls_off_as_the_extension_says():
    """KHR_lights_punctual: intensity / d^2 inside the range, times clamp(1 - (d/range)^4, 0, 1)."""
    from polarbump_gl.reference.lights import light_at

    li = PunctualLight("point", (1.0, 0.5, 0.25), 8.0, position=(0.0, 0.0, 0.0), range=4.0)
    p = np.array([[2.0, 0.0, 0.0], [0.0, 3.0, 0.0], [5.0, 0.0, 0.0]])
    l, radiance = light_at(li, p)
    expect = 8.0 * np.array([(1 - 0.5**4) / 4, (1 - 0.75**4) / 9, 0.0])
    np.testing.assert_allclose(radiance[:, 0], expect, rtol=1e-12)  # float64 arithmetic only
    np.testing.assert_allclose(radiance[:, 2], expect * 0.25, rtol=1e-12)
    np.testing.assert_allclose(l[0], [-1.0, 0.0, 0.0])


def test_spot_cone_is_full_inside_inner_and_dark_outside_outer():
    from polarbump_gl.reference.lights import light_at

    li = PunctualLight("spot", (1, 1, 1), 1.0, position=(0, 0, 0), direction=(0, 0, -1), inner_cone=0.2, outer_cone=0.4)
    at = np.array([[0.0, 0.0, -1.0], [np.tan(0.3), 0.0, -1.0], [np.tan(0.5), 0.0, -1.0]])
    _, radiance = light_at(li, at)
    d2 = (at**2).sum(1)
    inner, outer = np.cos(0.2), np.cos(0.4)
    mid = ((np.cos(0.3) - outer) / (inner - outer)) ** 2  # the extension's smooth cone, squared
    np.testing.assert_allclose(radiance[:, 0] * d2, [1.0, mid, 0.0], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("scene_name,method", regress.LIT_GOLDEN_CASES)
def test_golden_frames_under_lights(renderer, scene_name, method):
    regress.assert_golden(regress.golden_render(renderer, scene_name, method), regress.golden_path(scene_name, method))
