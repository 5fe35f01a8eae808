"""Hard cases of the paper's formulas, one named test per case, on the figures that
python render.py hard-cases prints and docs/hard_cases.md tabulates.

Units: "levels" are linear intensity x 255 (compare.py); vector errors are absolute, float32
has a unit roundoff of 6e-8 (so a handful of operations on unit vectors stays below 2e-7).
"""

import numpy as np
import pytest

from polarbump_gl.builtin import primitives
from polarbump_gl.builtin.scenes import SMALL_SCENES, builtin_scene, bump_map
from polarbump_gl.geometry.polar_frame import choose_axis, polar_axis, rotation_to_y
from polarbump_gl.lab.hard_cases.cases.method_table import axis_report
from polarbump_gl.lab.hard_cases.measure import ALL_METHODS, measure_scene
from polarbump_gl.lab.hard_cases.registry import CASES
from polarbump_gl.lab.hard_cases.scenes import make_scene
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.scene.material import Material

pytestmark = pytest.mark.gl

NEW = ("polar-stable", "polar-safe", "polar-twist")
F32 = 2e-7  # a few float32 roundings of unit-vector arithmetic (unit roundoff 6e-8)
MESA_ASIN = 6e-4  # llvmpipe's asin is a polynomial approximation, measured error 3.9e-4 rad


@pytest.fixture(scope="module")
def case(renderer):
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = CASES[name].measure(renderer)
        return cache[name]

    return get


# -- 1. the pole ------------------------------------------------------------------------------
def test_case1_pole_no_nan_and_the_polar_frame_turns_with_a_tiny_tilt(case):
    r = case("1")
    for key, per_method in r["probe"].items():
        for m, v in per_method.items():
            assert v["finite"], (key, m)
    for tilt in ("1e-06", "0.001"):
        for m in ("polar", "polar-stable"):
            # 64 azimuths of the tilt: T follows them all the way round (360 x 63/64 = 354 deg):
            # the frame is singular at the pole in both forms of eq. 5
            assert r["probe"][f"+Y tilt {tilt}"][m]["T_turn_deg"] > 350
            assert r["probe"][f"-Y tilt {tilt}"][m]["T_turn_deg"] > 350
    for per_method in r["probe"].values():
        assert per_method["polar-stable"]["N_to_z_err"] < F32  # L''.z = N.L to float32 rounding
        assert per_method["polar"]["N_to_z_err"] < MESA_ASIN
    for tilt, per_method in r["plane"].items():
        assert all(v["finite"] for v in per_method.values()), tilt
        # N exactly +Y: polar-stable's beta = 0 is defined, so GL equals the reference to 8-bit noise
        assert per_method["polar-stable"]["impl_max"] < 0.25
        # polar-twist follows the UV frame: its frame is tbn's (twist 0) and so is the light
        assert per_method["polar-twist"]["method_max"] < 0.25
        assert per_method["polar-safe"]["twist_span_deg"] < 0.01  # axis off the pole: one constant turn
    assert r["plane"]["tilt 1e-06"]["polar"]["twist_span_deg"] > 350


def test_case1_pole_facing_the_camera_frame_jump_and_lighting_error(case):
    r = case("1")
    top = r["pole_top"]
    # adjacent pixels around the pole see T a quarter turn or more apart: discontinuous
    assert top["polar"]["frame_jump_deg"] >= 60 and top["polar-stable"]["frame_jump_deg"] >= 60
    # polar-safe's axis is hidden here (|A.Y| = 0.17): it turns no faster than the UV frame + 3 deg
    assert top["polar-safe"]["frame_jump_deg"] <= top["tbn"]["frame_jump_deg"] + 3
    assert top["polar"]["twist_max_deg"] > 170 and top["polar"]["method"]["p99_9"] > 100
    assert top["polar-twist"]["twist_max_deg"] < 1.0
    assert top["polar-twist"]["method"]["max"] < 1.0  # within one 8-bit level of tbn
    sp = r["sphere_pole"]
    # the requirement: no discontinuity on the sphere-pole scene (tbn itself jumps at
    # the UV pole, which faces the camera there: 127 deg)
    assert sp["polar-safe"]["frame_jump_deg"] < 15
    assert sp["tbn"]["frame_jump_deg"] > 90


def test_case1_polar_safe_axis_is_hidden_on_sphere_pole(renderer):
    rep = axis_report(builtin_scene("sphere-pole"), renderer)
    assert rep["visible_pixels_within_2deg_of_axis"] == 0
    assert rep["closest_visible_normal_deg"] > 5
    assert rep["min_angle_to_vertex_normal_deg"] > 1.9  # the largest gap of a 128 x 64 UV sphere


# -- 2, 3, 4: quadrants, the +-pi wrap, asin near |y| = 1 ---------------------------------------
def test_case2_atan2_quadrants_against_the_rotation_matrix(case):
    r = case("2")
    assert min(r["z_negative_N"], r["z_negative_L"], r["z_zero_N"], r["z_zero_L"]) > 0
    assert r["numpy_atan2_max_err"] < 1e-12  # float64 on unit vectors
    assert r["polar-stable"]["gl_max_err"] < F32
    assert r["polar"]["gl_max_err"] < MESA_ASIN
    naive = r["naive_atan"]
    assert naive["wrong_when_z_signs_differ"] == 1.0  # off by pi for one of the two vectors
    assert naive["wrong_when_z_signs_agree"] == 0.0  # both off by pi: d is unchanged
    assert naive["max_err"] > 1.9 and naive["nan_for_x_eq_z_eq_0"]


def test_case3_beta_difference_crossing_pi_equals_the_unwrapped(case):
    r = case("3")
    assert r["d_range"][0] < -5.6  # the pairs really straddle +-pi
    assert r["numpy_wrapped_vs_unwrapped"] < 1e-12
    # float32: the large |d| costs an ulp of 6.3 (5e-7) at most; no worse than the unwrapped control
    assert r["crossing"]["polar-stable"] < F32
    assert r["crossing"]["polar"] <= r["control"]["polar"] + 5e-7


def test_case4_near_y_asin_loses_the_horizontal_part_polar_stable_keeps_it(case):
    r = case("4")
    for key in ("+Y eps 0.0001", "-Y eps 0.0001", "+Y eps 1e-05", "-Y eps 1e-05", "+Y eps 0.001"):
        assert r[key]["polar-stable"]["max_err"] < F32
        assert r[key]["polar"]["max_err"] > 1e-4  # more than the whole 1e-4 horizontal part
    ex = r["example_L''"]
    assert abs(ex["polar"][0]) < 1e-6  # docs/method.md: 4e-8 instead of 1e-4
    assert abs(ex["polar-stable"][0] - 1e-4) < 1e-10  # exact to float32 rounding of 1e-4
    frame = r["render_light_1e-4_from_Y"]
    assert frame["polar-stable"]["L''_max_angle_deg"] < 1e-3
    assert frame["polar"]["L''_max_angle_deg"] > 10 * frame["polar-stable"]["L''_max_angle_deg"]
    assert frame["polar"]["max_levels"] < 1.0  # in 8-bit colour the asin error is still sub-level


# -- 5, 6, 7 ------------------------------------------------------------------------------------
def test_case5_grazing_and_back_facing_light_no_direct_light_no_sparkles(case):
    r = case("5")
    for label, per_method in r["plane"].items():
        for m, dev in per_method.items():
            assert dev < 1e-6, (label, m)  # ambient * base in float32 vs float64
    for m, v in r["terminator"].items():
        assert v["lit_beyond_horizon"] == 0, m
        assert v["gate_disagreements"] == 0, m
    assert r["without_gate"]["pixels_lit_beyond_horizon"] > 100  # what the gate prevents


@pytest.mark.parametrize("method", ["tbn"] + list(NEW))
def test_case6_degenerate_halfway_no_nan_no_specular(case, method):
    r = case("6")
    assert r["probe"][method]["finite"]
    assert r["probe"][method]["max_specular"] == 0.0
    assert r["frame"][method]["finite"]
    # GL against the float64 reference at the L = -V pixel itself: both zero H'', so only the
    # ambient and diffuse terms remain, equal to float32 rounding
    assert r["frame"][method]["centre_gl_minus_ref_levels"] < 0.25


def test_case6_polar_paper_form_has_no_specular_at_degenerate_halfway(case):
    assert case("6")["probe"]["polar"]["max_specular"] == 0.0


def test_case7_interpolated_normals_must_be_normalised(case):
    r = case("7")
    assert r["min_length"] < 0.95  # a 12 x 6 sphere: the mid-face normal is 6.5 % short
    for m, v in r["methods"].items():
        assert v["unnormalised_max_levels"] > 5, m  # skipping the normalisation is visible
        assert v["gl_impl_max_levels"] < 0.25, m  # scene.frag normalises: GL = reference
    assert r["methods"]["polar-stable"]["unnormalised_max_levels"] > 50  # |L''| = |N|, then ^40


# -- 8. degenerate UVs ----------------------------------------------------------------------------
def test_case8_degenerate_uvs_tangents_stay_a_unit_orthogonal_frame(case):
    r = case("8")
    for label, v in r.items():
        if label == "mirror seam weld":
            continue
        assert v["finite"] and v["gl_finite"], label
        assert v["max_len_err"] < 1e-9 and v["max_T.N"] < 1e-9, label  # float64 Gram-Schmidt
        assert set(v["w_values"]) <= {-1.0, 1.0}, label
        assert v["impl_max_levels"] < 0.25, label
    assert r["mirrored islands"]["w_values"] == [-1.0, 1.0]
    # with the weld split by UV orientation, polar-twist equals tbn on the mirrored mesh
    assert r["mirror seam weld"]["polar_twist_vs_tbn_split_weld_max_levels"] < 0.25


def test_case8_mirror_seam_keeps_each_islands_handedness(case):
    assert case("8")["mirror seam weld"]["vertices_with_other_islands_w"] == 0


# -- 9, 10, 11 -------------------------------------------------------------------------------------
def test_case9_normal_map_texels_and_quantisation(case):
    r = case("9")
    d, q = r["decode"], r["quantisation"]
    assert d["(0.5, 0.5, 1.0) exactly"]["tilt_deg"] == 0.0
    assert d["(0.5, 0.5, 0.5) exactly"]["normal"] == [0.0, 0.0, 1.0]  # zero length -> flat
    # 8 bits hold 128/255, not 0.5: a "flat" texel tilts by atan(sqrt(2)/255) = 0.318 deg
    assert d["8-bit (128, 128, 255)"]["tilt_deg"] == pytest.approx(0.3178, abs=1e-3)
    assert d["8-bit (127, 127, 255)"]["tilt_deg"] == pytest.approx(0.3178, abs=1e-3)
    assert d["8-bit (128, 128, 255)"]["lighting_vs_no_map_max_levels"] < 1.0
    assert d["16-bit (32768, 32768, 65535)"]["lighting_vs_no_map_max_levels"] < 0.01
    assert r["cancelling_average"] == [0.0, 0.0, 1.0]
    assert q["8-bit"]["max_angle_deg"] < 0.4 and q["8-bit"]["lighting_max_levels"] < 3.0
    assert q["16-bit"]["max_angle_deg"] < 0.02 and q["16-bit"]["lighting_max_levels"] < 0.05


def test_case9_near_zero_texels_decode_flat(case):
    assert case("9")["decode"]["8-bit (128, 128, 128)"]["tilt_deg"] == 0.0


def test_case10_extreme_scales_match_unit_scale_within_one_level(case):
    r = case("10")
    for scale, per_method in r.items():
        for m, v in per_method.items():
            assert v["finite"] and v["coverage_differs_px"] == 0, (scale, m)
            assert v["max_levels"] <= 1.0, (scale, m)  # the issue: within 1/255


def test_case11_adversarial_input_rejected_on_load(case):
    r = case("11")
    for label, problem in r.items():
        if label == "cli":
            continue
        if "good" in label:
            assert problem == "loaded", label
            continue
        assert problem != "loaded", label
        if "NaN" in label or "Inf" in label:
            kind = {
                "position": "POSITION" if label.startswith("GLB") else "positions",
                "normal": "NORMAL" if label.startswith("GLB") else "normals",
                "UV": "TEXCOORD" if label.startswith("GLB") else "UVs",
            }[label.split()[-1]]
            assert "NaN or Inf" in problem and kind in problem, (label, problem)
        else:
            assert "index" in problem and "range" in problem, (label, problem)
    assert r["cli"]["returncode"] == 2
    assert len(r["cli"]["stderr"].splitlines()) == 1 and "Traceback" not in r["cli"]["stderr"]


# -- beyond the paper -------------------------------------------------------------------------------
def test_seam_facing_the_camera_no_jump_in_any_per_fragment_method(case):
    r = case("seam")
    assert r["seam_pixels"] > 500
    for m in ALL_METHODS:
        # polar's 0.72 is llvmpipe's asin (case 4), the others are float32 rounding
        assert r[m]["implementation"]["max"] < 1.0, m
    # polar-twist turns onto the UV tangent, so it follows tbn's frame there too
    assert r["polar-twist"]["method_max_at_seam"] < 0.5
    for m in ("polar", "polar-stable"):
        # their frame is continuous across the seam; MikkTSpace's is one-sided there (each side's
        # duplicates keep their own cells' tangent), so they differ by that jump: 1.59 measured
        assert r[m]["method_max_at_seam"] < 2.0, m
    assert r["polar-twist"]["frame_jump_deg"] <= r["tbn"]["frame_jump_deg"] + 1.0


def test_twist_is_interpolated_as_a_vector_not_an_angle(case):
    r = case("twist-wrap")
    assert r["corner_gamma_deg"][0] < -178 and r["corner_gamma_deg"][1] > 178
    assert r["vector_interpolation_vs_tbn"]["max"] < 0.25
    assert r["angle_interpolation_vs_tbn"]["max"] > 50  # the long way round through 0


@pytest.mark.parametrize("scene_name", ["sphere-pole", "torus", "tangents", "sphere-equator", "default", "plane"])
def test_polar_twist_method_error_close_to_implementation_error(renderer, scene_name):
    st = measure_scene(renderer, builtin_scene(scene_name), ("polar-twist",))["polar-twist"]
    # twist interpolation differs from tbn's tangent interpolation only at second order in the
    # triangle size (two charts keep the polar frame >= 45 deg from its pole): < 1 level anywhere,
    # the implementation error alone is 0.03 .. 0.17
    assert st["method"]["max"] < 1.0
    assert st["method"]["p99_9"] < st["implementation"]["p99_9"] + 0.35


def test_polar_twist_on_mirrored_uvs(renderer, case):
    st = measure_scene(renderer, builtin_scene("mirrored"), ("polar-twist",))["polar-twist"]
    assert st["implementation"]["max"] < 0.25
    # w = -1 on the mirrored island is followed; the residue is the mirror-seam weld of case 8
    # (tbn's own frame there), which a split weld removes (0.06 levels)
    assert case("8")["mirror seam weld"]["polar_twist_vs_tbn_split_weld_max_levels"] < 0.25
    assert st["method"]["mean"] < 0.5


def test_polar_twist_double_sided_back_faces(renderer):
    quad = primitives.plane(2.0, 8, uv_repeat=(2.0, 2.0)).transformed(primitives.rotation((0, 1, 0), 30))
    sc = make_scene(
        quad,
        (0.4, 0.3, -3.2),
        (0.3, 0.5, -1.0),
        name="back",
        material=Material(normal_map=bump_map(), double_sided=True),
    )
    st = measure_scene(renderer, sc, ("polar-twist",))["polar-twist"]
    assert st["implementation"]["max"] < 0.25 and st["method"]["max"] < 0.25


# -- polar-safe's axis -------------------------------------------------------------------------------
def test_polar_safe_axis_choice():
    plane = builtin_scene("plane").mesh
    assert np.allclose(polar_axis(plane).axis, [0, 1, 0])  # +Y already clear: the paper's frame kept
    mirrored = builtin_scene("mirrored").mesh
    ax = polar_axis(mirrored)
    n = mirrored.normals[0]
    assert abs(ax.axis @ n) < 1e-9 and ax.min_angle_deg == pytest.approx(90.0)
    want = np.array([0.0, 1.0, 0.0]) - n * n[1]
    assert np.allclose(ax.axis, want / np.linalg.norm(want))  # the clear axis nearest +Y
    sphere = primitives.uv_sphere(1.0, 64, 32)
    a, cos_min = choose_axis(sphere.normals)
    assert np.degrees(np.arccos(cos_min)) > 3.5  # a 64 x 32 sphere's widest gap (cells 5.6 deg)
    assert np.array_equal(choose_axis(sphere.normals)[0], a)  # deterministic
    for axis in (a, np.array([0.0, -1.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])):
        r = rotation_to_y(axis)
        assert np.allclose(r @ axis, [0, 1, 0]) and np.allclose(r @ r.T, np.eye(3))
        assert np.linalg.det(r) == pytest.approx(1.0)
    assert abs(polar_axis(mirrored).axis2 @ ax.axis) < 1e-12  # the second chart is perpendicular


# -- every new variant renders finite on every built-in scene (trilinear: the user's path; the
# values against the reference are test_reference.py's, on the same scenes) -------------------
@pytest.mark.parametrize("method", NEW)
def test_new_variants_render_finite_on_every_builtin_scene(renderer, method):
    assert method in METHODS
    for name in SMALL_SCENES:
        f = renderer.render(builtin_scene(name), method, (160, 120))
        assert np.isfinite(f.color).all() and f.mask.mean() > 0.05, name


def test_render_cli_accepts_the_new_methods(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    from PIL import Image

    root = Path(__file__).resolve().parent.parent
    res = subprocess.run(
        [
            sys.executable,
            str(root / "render.py"),
            "--scene",
            "sphere-pole",
            "--method",
            ",".join(NEW),
            "--size",
            "96x72",
            "-o",
            str(tmp_path / "f.png"),
        ],
        capture_output=True,
        text=True,
        cwd=root,
    )
    assert res.returncode == 0, res.stderr
    for m in NEW:
        px = np.asarray(Image.open(tmp_path / f"f_{m}.png").convert("RGB")).astype(int)
        assert px.std() > 10, m  # a shaded sphere, not a blank frame


def test_tangents_turning_past_120_degrees_break_the_packed_handedness(case):
    r = case("tangent-turn")
    for key, row in r.items():
        # tbn renormalises the interpolated tangent, polar-twist has w as its own attribute:
        # float32 rounding only (the plane's other cases are 0.015 .. 0.016 at p99.9)
        assert row["tbn"]["p99_9"] < 0.1 and row["polar-twist"]["p99_9"] < 0.1, key
    for m in ("polar-world", "polar-world-lean"):
        # w in the pair's length survives a turn up to 120 degrees (|t| >= cos(60) = 0.5, x 3 > 1.5)
        for turn in (60, 100):
            assert r[f"w-1 turn {turn}"][m]["p99_9"] < 0.1, (m, turn)
            assert r[f"w+1 turn {turn}"][m]["p99_9"] < 0.1, (m, turn)
        # past it, mirrored UVs decode as unmirrored in the middle of each triangle: tens of levels
        assert r["w-1 turn 130"][m]["p99_9"] > 20 and r["w-1 turn 160"][m]["p99_9"] > 20, m
        assert r["w+1 turn 160"][m]["p99_9"] < 0.1, m  # w = +1 is the default decode
