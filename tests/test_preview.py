"""The preview window under Xvfb: scripted input, screenshots against the offscreen renderer.

One scripted run (module fixture) walks through the keys and mouse moves and saves a
screenshot after each step; each test replays the same camera, light and method offscreen
(Renderer.render + to_srgb8, the PNG path) and compares.
"""

import json
import os
import select
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.builtin.primitives import ASSETS_DIR
from polarbump_gl.builtin.scenes import builtin_scene
from polarbump_gl.cli.preview import controls
from polarbump_gl.formats.maps.decode import decode_normal_map, load_image
from polarbump_gl.formats.output.frame import to_srgb8
from polarbump_gl.formats.output.heatmap import heatmap
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene import orbit
from polarbump_gl.scene.light import Light

pytestmark = [pytest.mark.gl, pytest.mark.window]

ROOT = Path(__file__).resolve().parent.parent
SIZE = (160, 120)
FRAMES = 8
# The window pass sRGB-encodes in float32 GLSL, to_srgb8 in float64: a value within float32
# rounding of a half level can land on either side (1 level), as README.md states. Measured:
# 3 of 1.44 million channel values 1 level off at 800x600, 0 on every scripted frame here.
TOL = 1
OFF_SHARE = 1e-4  # of channel values 1 level off: 50x the share measured at 800x600 (2e-6)
POLAR_KEY = str(list(METHODS).index("polar") + 1)  # keys follow METHODS order, read at run time
TBN_KEY = str(list(METHODS).index("tbn") + 1)
BUMPS = ASSETS_DIR / "bumps_normal.png"


def _env(display=None):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "XAUTHORITY")}
    if display:
        env["DISPLAY"] = display
    return env


def _preview(args, env, cwd, timeout=60):
    return subprocess.run(
        [sys.executable, str(ROOT / "render.py"), "preview", *map(str, args)],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.fixture(scope="module")
def display():
    """A private Xvfb server; -displayfd picks a free display and says when it is ready."""
    pytest.importorskip("moderngl_window", reason="needs the `preview` extra (in `dev`)")
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.skip("Xvfb is not installed (Debian: apt-get install xvfb; .ci/run installs it)")
    rd, wr = os.pipe()
    proc = subprocess.Popen(
        [xvfb, "-displayfd", str(wr), "-screen", "0", "640x480x24", "-nolisten", "tcp"],
        pass_fds=(wr,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(wr)
    try:
        ready, _, _ = select.select([rd], [], [], 30)
        number = os.read(rd, 32).decode().strip() if ready else ""
        if not number:
            raise RuntimeError("Xvfb did not start within 30 s")
        yield f":{number}"
    finally:
        os.close(rd)
        proc.terminate()
        proc.wait(10)


# -- the scripted run --------------------------------------------------------------------
DRAG = (40, 20)  # left-drag: orbit
LIGHT_DRAG = (30, -15)  # right-drag: turn the light (right and up)
SCROLL = 2  # wheel steps: zoom in
RESIZED = (200, 100)


def _shot_event(shots, frame, name):
    return {"frame": frame, "screenshot": str(shots / f"{name}.png")}


def _equator_script(shots: Path) -> list:
    return [
        _shot_event(shots, 0, "tbn"),
        {"frame": 1, "key": POLAR_KEY},
        {"frame": 1, "key": "d"},
        _shot_event(shots, 1, "equator_diff"),
        {"frame": 2, "key": "d"},
        {"frame": 2, "key": TBN_KEY},
        {"frame": 2, "drag": list(DRAG)},
        _shot_event(shots, 2, "orbit"),
        {"frame": 3, "drag": list(LIGHT_DRAG), "button": "right"},
        {"frame": 3, "key": "left"},
        {"frame": 3, "scroll": SCROLL},
        _shot_event(shots, 3, "light_zoom"),
        {"frame": 4, "key": "+"},
        {"frame": 4, "key": "s"},
        _shot_event(shots, 4, "scale"),
        {"frame": 5, "key": "r"},
        _shot_event(shots, 5, "reset"),
        {"frame": 6, "resize": list(RESIZED)},
        _shot_event(shots, 6, "resized"),
    ]


def _pole_script(shots: Path) -> list:
    return [
        _shot_event(shots, 0, "pole_tbn"),
        {"frame": 1, "key": POLAR_KEY},
        _shot_event(shots, 1, "pole_polar"),
        {"frame": 2, "key": "d"},
        _shot_event(shots, 2, "pole_diff"),
    ]


def _run(display, tmp, scene, script, frames):
    path = tmp / "script.json"
    path.write_text(json.dumps(script))
    res = _preview(
        [
            "--scene",
            scene,
            "--size",
            f"{SIZE[0]}x{SIZE[1]}",
            "--script",
            path,
            "--frames",
            frames,
            "--screenshot",
            tmp / "final.png",
            "--shots",
            tmp / "shots",
        ],
        _env(display),
        tmp,
    )
    assert res.returncode == 0, res.stderr
    return tmp


@pytest.fixture(scope="module")
def run(display, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("equator")
    return _run(display, tmp, "sphere-equator", _equator_script(tmp), FRAMES)


@pytest.fixture(scope="module")
def pole_run(display, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("pole")
    return _run(display, tmp, "sphere-pole", _pole_script(tmp), 3)


def _shot(tmp, name):
    return np.asarray(Image.open(tmp / f"{name}.png").convert("RGB")).astype(int)


def _assert_matches(shot, expected):
    diff = np.abs(shot - expected)
    assert diff.max() <= TOL
    # rounding noise touches few values; a biased encode (truncating, say) moves about half by a level
    assert np.mean(diff > 0) <= OFF_SHARE


def _offscreen(renderer, scene, method, size=SIZE):
    f = renderer.render(scene, method, size)
    return to_srgb8(f.color, f.mask).astype(int)


@pytest.fixture(scope="module")
def home():
    return builtin_scene("sphere-equator")


def _orbited(scene):
    return scene.with_(
        camera=orbit.orbit(scene.camera, -DRAG[0] * controls.ORBIT_DEG_PER_PX, DRAG[1] * controls.ORBIT_DEG_PER_PX)
    )


def _lit_and_zoomed(scene):
    s = _orbited(scene)
    k = controls.LIGHT_DEG_PER_PX
    d = orbit.turn_light(s.light.direction, s.camera, LIGHT_DRAG[0] * k, -LIGHT_DRAG[1] * k)
    d = orbit.turn_light(d, s.camera, -controls.LIGHT_DEG_PER_KEY, 0.0)
    dist = np.linalg.norm(s.camera.eye - s.camera.target)
    cam = orbit.zoom(s.camera, controls.ZOOM_PER_STEP**SCROLL, 0.0, 1e9)
    assert np.linalg.norm(cam.eye - cam.target) < dist  # the wheel moved the eye in
    return s.with_(camera=cam, light=Light(d, s.light.intensity, s.light.ambient))


def _scaled(scene):
    s = _lit_and_zoomed(scene)
    mat = replace(s.material, normal_map=decode_normal_map(load_image(BUMPS), BUMPS, controls.SCALE_STEP))
    return s.with_(material=mat)


def test_first_frame_equals_the_offscreen_render(run, renderer, home):
    shot = _shot(run, "tbn")
    assert shot.shape == (SIZE[1], SIZE[0], 3)
    _assert_matches(shot, _offscreen(renderer, home, "tbn"))


def test_method_key_switches_to_polar(pole_run, renderer):
    pole = builtin_scene("sphere-pole")
    tbn, polar = _shot(pole_run, "pole_tbn"), _shot(pole_run, "pole_polar")
    _assert_matches(tbn, _offscreen(renderer, pole, "tbn"))
    _assert_matches(polar, _offscreen(renderer, pole, "polar"))
    # with the pole facing the camera the polar frame twists: the key visibly changed the method
    assert np.mean(np.abs(polar - tbn).max(axis=2) > 8) > 0.1


def _expected_heatmap(renderer, scene, method):
    a, b = renderer.render(scene, method, SIZE), renderer.render(scene, "tbn", SIZE)
    d = np.abs(to_srgb8(a.color, a.mask).astype(int) - to_srgb8(b.color, b.mask).astype(int)).max(axis=2)
    both = a.mask & b.mask
    return d, both


def _ramp(levels):
    """The heatmap colour of a difference of `levels` at the preview's default --diff-max 32."""
    one = np.full((1, 1), float(levels))
    return heatmap(one, np.ones((1, 1), bool), 32.0, "")[0, 0].astype(int)


def test_difference_view_is_zero_where_the_methods_agree(run, renderer, home):
    shot = _shot(run, "equator_diff")
    d, both = _expected_heatmap(renderer, home, "polar")
    body = np.zeros_like(both)
    body[20:] = True  # below the heatmap's title text
    agree = both & body & (d == 0)
    # seen from the equator, polar and tbn agree to the 8-bit level on almost all the sphere
    assert agree.sum() > 0.9 * (both & body).sum()
    assert (shot[agree] == _ramp(0)).all(axis=1).all()
    # where they differ by one level the view is not black: it shows the difference
    one = both & body & (d == 1)
    assert one.sum() > 10
    assert (shot[one] == _ramp(1)).all(axis=1).all()
    assert (shot[~both & body] == (40, 40, 40)).all()  # uncovered: the heatmap's grey


def test_difference_view_lights_up_where_they_disagree(pole_run, renderer):
    shot = _shot(pole_run, "pole_diff")
    d, both = _expected_heatmap(renderer, builtin_scene("sphere-pole"), "polar")
    body = both.copy()
    body[:20] = False
    expected = np.array([_ramp(v) for v in range(33)])[np.minimum(d, 32)]
    match = (shot[body] == expected[body]).all(axis=1)
    assert match.mean() > 0.99  # each pixel shows its own difference (a level apart at most elsewhere)
    assert np.mean(d[body] > 8) > 0.1  # and the pole view really is where they differ


def test_left_drag_orbits_the_camera(run, renderer, home):
    shot = _shot(run, "orbit")
    _assert_matches(shot, _offscreen(renderer, _orbited(home), "tbn"))
    assert np.abs(shot - _offscreen(renderer, home, "tbn")).max() > 50  # it did move


def test_right_drag_arrows_and_wheel_move_light_and_camera(run, renderer, home):
    shot = _shot(run, "light_zoom")
    _assert_matches(shot, _offscreen(renderer, _lit_and_zoomed(home), "tbn"))
    assert np.abs(shot - _offscreen(renderer, _orbited(home), "tbn")).max() > 50


def test_plus_key_scales_the_normals_and_s_saves_the_frame(run, renderer, home):
    shot = _shot(run, "scale")
    # the window rescales its decoded map; decoding the texels again at the new scale is the same
    _assert_matches(shot, _offscreen(renderer, _scaled(home), "tbn"))
    assert np.abs(shot - _shot(run, "light_zoom")).max() > 8
    saved = sorted((run / "shots").glob("preview_sphere-equator_tbn_*.png"))
    assert len(saved) == 1
    assert (np.asarray(Image.open(saved[0]).convert("RGB")) == shot).all()


def test_r_resets_the_camera_and_keeps_the_light(run, renderer, home):
    s = _scaled(home)
    _assert_matches(_shot(run, "reset"), _offscreen(renderer, s.with_(camera=home.camera), "tbn"))


def test_resize_keeps_the_aspect_and_screenshot_saves_the_last_frame(run, renderer, home):
    expected = _offscreen(renderer, _scaled(home).with_(camera=home.camera), "tbn", RESIZED)
    for name in ("resized", "final"):
        shot = _shot(run, name)
        assert shot.shape == (RESIZED[1], RESIZED[0], 3)
        _assert_matches(shot, expected)


def test_esc_quits_and_a_timed_event_fires(display, tmp_path, renderer, home):
    script = tmp_path / "esc.json"
    script.write_text(json.dumps([{"t": 0.0, "key": "esc"}]))  # no --frames: only Esc ends the run
    res = _preview(
        [
            "--scene",
            "sphere-equator",
            "--size",
            f"{SIZE[0]}x{SIZE[1]}",
            "--script",
            script,
            "--screenshot",
            tmp_path / "last.png",
        ],
        _env(display),
        tmp_path,
        timeout=30,
    )
    assert res.returncode == 0, res.stderr
    _assert_matches(_shot(tmp_path, "last"), _offscreen(renderer, home, "tbn"))


# -- no window ---------------------------------------------------------------------------
def test_no_display_is_one_line_and_exit_2(tmp_path):
    pytest.importorskip("moderngl_window", reason="needs the `preview` extra (in `dev`)")
    res = _preview(["--frames", "1"], _env(None), tmp_path)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "xvfb-run" in lines[0], res.stderr


def test_missing_extra_is_one_line_and_exit_2(tmp_path):
    code = (
        "import sys; sys.modules['moderngl_window'] = None; from polarbump_gl.cli.main import main; "
        "sys.exit(main(['preview', '--frames', '1']))"
    )
    res = subprocess.run([sys.executable, "-c", code], env=_env(None), cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "`preview` extra" in lines[0], res.stderr


@pytest.mark.parametrize(
    "events, problem",
    [
        ([{"frame": 1}], "exactly one action"),
        ([{"key": "2"}], '"frame" or "t"'),
        ([{"frame": 1, "key": "F13"}], "s.json: [0].key: expected one of 0, 1, 2"),
        ([{"frame": 5, "key": "2"}], "never drawn"),
        ([{"frame": 0, "drag": [1]}], "s.json: [0].drag: expected 2 items, got 1"),
        # a dict where a scalar belongs (issue 20's fuzz: it was "unhashable type: 'dict'")
        ([{"frame": 0, "key": {"k": 1}}], "s.json: [0].key: expected one of 0, 1, 2"),
        ([{"frame": {"a": 1}, "key": "2"}], "s.json: [0].frame: expected a whole number >= 0, got {'a': 1}"),
        ([{"t": 0, "scroll": [1]}], "s.json: [0].scroll: expected a number >= -1000 and <= 1000, got [1]"),
        # found by the fuzz: a size past the option's limit was an ArgumentTypeError traceback
        ([{"t": 0, "resize": [2**64, 48]}], "s.json: [0].resize[0]: expected a whole number >= 1 and <= 16384"),
        ({"frame": 0}, "JSON list"),
    ],
)
def test_bad_script_is_one_line_and_exit_2(tmp_path, events, problem):
    script = tmp_path / "s.json"
    script.write_text(json.dumps(events))
    res = _preview(["--script", script, "--frames", "3"], _env(None), tmp_path)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and problem in lines[0], res.stderr


# -- the maths behind the mouse ------------------------------------------------------------
def test_rescaled_normals_equal_decoding_at_the_new_scale():
    texels = load_image(BUMPS)
    for k in (0.25, controls.SCALE_STEP, 3.0):
        direct = decode_normal_map(texels, BUMPS, 1.5 * k)
        rescaled = controls.rescale_normals(decode_normal_map(texels, BUMPS, 1.5), k)
        assert np.abs(direct - rescaled).max() < 1e-6  # float32 rounding of a unit vector


def test_orbit_moves_the_eye_as_the_mouse_says(home):
    cam = home.camera
    right, up, _ = orbit.view_axes(cam)
    moved = orbit.orbit(cam, 10.0, 0.0)  # positive yaw: the eye moves to its right
    assert np.dot(moved.eye - cam.eye, right) > 0
    assert np.linalg.norm(moved.eye - moved.target) == pytest.approx(np.linalg.norm(cam.eye - cam.target))
    higher = orbit.orbit(cam, 0.0, 30.0)
    assert orbit.elevation(higher) == pytest.approx(orbit.elevation(cam) + 30.0)
    assert orbit.elevation(orbit.orbit(cam, 0.0, -500.0)) == pytest.approx(-orbit.MAX_ELEVATION)
    near = orbit.zoom(cam, 1e-6, 0.5, 10.0)
    assert np.linalg.norm(near.eye - near.target) == pytest.approx(0.5)


def test_light_turns_towards_the_screen_direction(home):
    cam = home.camera
    right, up, back = orbit.view_axes(cam)
    d = orbit.turn_light(back, cam, 90.0, 0.0)
    assert d == pytest.approx(right)
    d = orbit.turn_light(back, cam, 0.0, 90.0)
    assert d == pytest.approx(up)


def test_msaa_view_equals_the_written_msaa_frame(display, renderer, tmp_path):
    """--samples 4 in the window: its screenshot is render.py's --samples 4 PNG of the same
    camera (the same resolve, blended over the background in linear light) to within a level."""
    from polarbump_gl.builtin.scenes import builtin_scene
    from polarbump_gl.formats.output.frame import frame_srgb8

    shot = tmp_path / "msaa.png"
    size = f"{SIZE[0]}x{SIZE[1]}"
    r = _preview(
        ["--scene", "torus", "--samples", "4", "--frames", "3", "--screenshot", shot, "--size", size],
        _env(display),
        tmp_path,
    )
    assert r.returncode == 0, r.stderr
    expected = frame_srgb8(renderer.render(builtin_scene("torus"), "tbn", SIZE, samples=4)).astype(int)
    diff = np.abs(_shot(tmp_path, "msaa") - expected)
    assert diff.max() <= TOL  # the window rounds in float32 GLSL, the writer in NumPy
