"""The core renderer: every variant compiles, the default scene renders, polar and tbn agree
where their frames coincide and differ where they do not."""

import numpy as np
import pytest

from polarbump_gl.builtin import scenes
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.gl.variant import bytes_per_vertex, method_defines, vertex_layout
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene.material import Material
from polarbump_gl.scene.scene import Scene

pytestmark = pytest.mark.gl

SIZE = (160, 120)


@pytest.mark.parametrize("method", list(METHODS))
@pytest.mark.parametrize("base_map", [False, True])
@pytest.mark.parametrize("write_light_t", [False, True])
def test_every_variant_compiles_and_links(renderer, method, base_map, write_light_t):
    m = METHODS[method]
    material = Material(base_color_map=np.ones((1, 1, 3), np.float32) if base_map else None)
    prog = renderer.program(method_defines(m, material, write_light_t))
    attrs = {name for name in prog if name.startswith("in_")}
    assert attrs == set(vertex_layout(m, material)[1])  # the program reads exactly what is uploaded


def test_polar_vertex_buffer_carries_no_tangent():
    assert bytes_per_vertex(METHODS["polar"]) == 32  # position 12 + normal 12 + uv 8
    assert bytes_per_vertex(METHODS["tbn"]) == 48  # + tangent xyz w 16
    assert bytes_per_vertex(METHODS["flat"]) == 24  # no texture read: no uv either


@pytest.fixture(scope="module")
def default_scene():
    return scenes.builtin_scene("default")


@pytest.mark.parametrize("method", ["tbn", "polar"])
def test_default_scene_renders_and_the_normal_map_matters(renderer, default_scene, method):
    frame = renderer.render(default_scene, method, SIZE)
    assert np.isfinite(frame.color).all()
    assert frame.mask.mean() > 0.1  # the sphere and torus cover well over a tenth of the frame
    flat = renderer.render(default_scene.with_(material=default_scene.material.__class__()), method, SIZE)
    assert (flat.mask == frame.mask).all()
    diff = np.abs(frame.color - flat.color)[frame.mask].max(axis=1)
    # the bumps tilt normals by up to ~67 degrees: many pixels must change by far more than 8-bit rounding
    assert np.mean(diff > 10 / 255) > 0.2


def _sphere_scene(pole_to_camera: bool) -> Scene:
    return scenes.builtin_scene("sphere-pole" if pole_to_camera else "sphere-equator")


def _latitude_mask(renderer, scene, frame, degrees_from_pole):
    """Pixels whose surface point is more than `degrees_from_pole` from either pole (+-Y of the mesh)."""
    from polarbump_gl.reference.frame import visible_surface

    s = visible_surface(renderer, scene, frame.mask.shape[::-1])
    n = s.image(s.normal, 0.0)
    return frame.mask & s.mask & (np.abs(n[..., 1]) < np.cos(np.radians(degrees_from_pole)))


def test_agreement_polar_equals_tbn_away_from_the_poles(renderer):
    scene = _sphere_scene(False)
    tbn = renderer.render(scene, "tbn", (200, 200))
    polar = renderer.render(scene, "polar", (200, 200))
    keep = _latitude_mask(renderer, scene, tbn, 15.0)
    assert keep.sum() > 10000
    d = np.abs(to_srgb8(tbn.color, tbn.mask).astype(int) - to_srgb8(polar.color, polar.mask).astype(int))
    # the frames coincide analytically here; what remains is tangent interpolation on a 128x64
    # sphere and float32 trig, which the issue bounds at 2 levels of the 8-bit output
    assert d[keep].max() <= 2


def test_difference_polar_twists_when_the_pole_faces_the_camera(renderer):
    scene = _sphere_scene(True)
    tbn = renderer.render(scene, "tbn", (200, 200))
    polar = renderer.render(scene, "polar", (200, 200))
    d = np.abs(to_srgb8(tbn.color, tbn.mask).astype(int) - to_srgb8(polar.color, polar.mask).astype(int)).max(axis=2)
    covered = d[tbn.mask]
    # the polar frame is twisted against the UV frame by up to 180 degrees here: the bumps are lit
    # from the wrong side, so a large share of pixels differ by tens of levels
    assert covered.max() > 60
    assert np.mean(covered > 8) > 0.1


def test_gl_objects_of_dead_meshes_are_released(renderer):
    """A batch renders many scenes with one Renderer: buffers must not pile up."""
    renderer.render(scenes.builtin_scene("plane"), "tbn", (16, 16))
    held = len(renderer._resources)
    for _ in range(4):
        renderer.render(scenes.builtin_scene("plane"), "tbn", (16, 16))
    assert len(renderer._resources) == held


def test_srgb8_encoding_is_the_srgb_curve_rounded():
    """to_srgb8's binary search over level edges equals rounding the sRGB curve itself."""
    from polarbump_gl.formats.output.frame import to_srgb8
    from polarbump_gl.formats.srgb import linear_to_srgb

    c = np.linspace(-0.1, 1.1, 600_000).reshape(-1, 1, 3)
    want = np.clip(np.rint(linear_to_srgb(c) * 255), 0, 255)
    got = to_srgb8(c, np.ones(c.shape[:2], bool))
    assert (got == want).all()  # exact: both are the same monotone function, rounded
    assert tuple(to_srgb8(np.full((1, 1, 3), 0.75), np.ones((1, 1), bool))[0, 0]) == (225, 225, 225)


def test_srgb8_float32_table_equals_the_edges_at_every_edge():
    """float32 frames take the bit-pattern table: at each level edge, the 129 float32 values
    around it (where a table could be off by one) and the specials get the same levels as the
    float64 binary search."""
    from polarbump_gl.formats.output.frame import to_srgb8
    from polarbump_gl.formats.srgb import SRGB8_EDGES

    e32 = SRGB8_EDGES.astype(np.float32).view(np.int32)
    bits = (e32[:, None] + np.arange(-64, 65)[None, :]).astype(np.int32).ravel()
    specials = np.float32([0.0, -0.0, -1.0, 1.0, 2.0, 1e-45, np.inf, -np.inf, np.nan]).view(np.int32)
    c32 = np.concatenate([bits, specials]).view(np.float32)
    c32 = np.repeat(c32, 3).reshape(-1, 1, 3)
    mask = np.ones(c32.shape[:2], bool)
    want = to_srgb8(c32.astype(np.float64), mask)
    assert (to_srgb8(c32, mask) == want).all()  # exact: the same count of edges <= x
    assert tuple(want[-3:, 0, 0]) == (255, 0, 0)  # inf is bright, -inf and NaN are black (nan_to_num)


def test_trilinear_filtering_averages_a_minified_normal_map(renderer):
    """Seen from far away, a map whose texels tilt alternately left and right must average
    towards flat under trilinear mipmapping, while bilinear level 0 aliases."""
    from polarbump_gl.builtin import primitives
    from polarbump_gl.scene.camera import Camera
    from polarbump_gl.scene.light import Light
    from polarbump_gl.scene.material import Material

    x = np.where(np.arange(256) % 2 == 0, 0.6, -0.6)
    nm = np.zeros((256, 256, 3), np.float32)
    nm[..., 0] = x[None, :]
    nm[..., 2] = np.sqrt(1 - 0.36)
    scene = Scene(
        primitives.plane(2.0, 1, uv_repeat=(8.0, 8.0)),
        Material(normal_map=nm, ks=0.0, kd=1.0),
        Light(np.array([1.0, 0.0, 1.0]), 1.0, 0.0),
        Camera(np.array([0.0, 0.0, 6.0]), np.zeros(3), (0.0, 1.0, 0.0), 20.0),
    )
    tri, bil = (renderer.render(scene, "tbn", (64, 64), f) for f in ("trilinear", "bilinear"))
    flat = np.cos(np.pi / 4) * 0.75  # the flat normal lit at 45 degrees: k_d C cos(45)
    tri_px, bil_px = tri.color[tri.mask][:, 0], bil.color[bil.mask][:, 0]
    # 2048 texels across ~20 pixels: the mip level that covers a pixel averages the +-0.6 tilts
    # to ~0, so trilinear lands within a few percent of flat; bilinear samples single texels
    assert abs(np.mean(tri_px) - flat) < 0.03 and np.std(tri_px) < 0.02
    assert np.std(bil_px) > 5 * np.std(tri_px)
