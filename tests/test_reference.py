"""Regression tests: GL against the float64 reference, method x scene, plus golden GL frames."""

import pytest

from polarbump_gl.gl.variant import bytes_per_vertex
from polarbump_gl.lab import validation
from polarbump_gl.methods.registry import METHODS
from polarbump_gl.metrics import TOLERANCE

from . import regress

pytestmark = pytest.mark.gl

BOUNDS = regress.load_bounds()
CASES = [(s, m) for s in regress.SCENES for m in METHODS]


def _bound(scene_name, method, kind):
    try:
        return BOUNDS[scene_name][method][kind]
    except KeyError:
        pytest.fail(
            f"no committed bound for {scene_name}/{method}: run python -m tests.make_goldens "
            f"--methods {method} and commit tests/goldens/method_bounds.json"
        )


@pytest.fixture(scope="module")
def measured(renderer):
    return regress.measured_cache(renderer)


@pytest.mark.parametrize("scene_name,method", CASES)
def test_implementation_error(measured, scene_name, method, request):
    m = measured(scene_name, method)
    st = m["implementation"]
    gl, ref, _ = m["frames"]
    # Nearest-entry sine tables are discontinuous in the angle: the reference reads the same
    # table, but where a float32 angle (Mesa's asin is good to ~4e-4 rad) and its float64
    # twin fall on either side of an entry boundary the pixel jumps by a whole entry. With
    # 256 entries over [-2pi, 2pi] (0.049 rad each) that is at most 2 x 4e-4 / 0.049 = 1.6 %
    # of angles, measured 0.17 % of pixels at worst; 0.5 % is allowed for these variants.
    need = 0.995 if method.endswith("-nearest") else 0.999
    where = (
        regress.dump_failure(request.node.name, gl, ref)
        if (st["interior"]["fraction_within_tolerance"] < need)
        else None
    )
    # Interior pixels: float32 GLSL against float64 NumPy on the same visibility, same bilinear
    # texel weights: the issue allows 2/255 on 99.9 % of covered pixels. The 0.1 % admits the
    # pole of the polar frame, where beta_N is ill-conditioned and float32 rounding of the
    # interpolated normal alone turns the frame (hard case 1).
    assert st["interior"]["fraction_within_tolerance"] >= need, f"see {where}"
    # Silhouette pixels are shaded by the same triangle at the same pixel centre as in the
    # interior (the reference reuses GL's coverage), so they get no looser bound; they are held
    # to their own measured maximum, which catches a coverage or edge-interpolation regression.
    rec = _bound(scene_name, method, "implementation")
    if "silhouette" in st:
        assert st["silhouette"]["max_levels"] <= regress.allowed(rec["silhouette_max_levels"])
    assert st["all"]["p99_9_levels"] <= regress.allowed(rec["p99_9_levels"])


@pytest.mark.parametrize("scene_name,method", CASES)
def test_method_error_within_committed_bound(measured, scene_name, method, request):
    m = measured(scene_name, method)
    st = m["method"]["all"]
    rec = _bound(scene_name, method, "method")
    gl, _, ref_tbn = m["frames"]
    ok = st["p99_9_levels"] <= regress.allowed(rec["p99_9_levels"]) and st["mean_levels"] <= regress.allowed(
        rec["mean_levels"]
    )
    where = None if ok else regress.dump_failure(request.node.name, gl, ref_tbn)
    assert ok, f"method error grew past the committed bound {rec}: {st}; see {where}"
    if method == "tbn":
        # tbn against reference tbn *is* the implementation error: the same small figure
        assert st["p99_9_levels"] == pytest.approx(m["implementation"]["all"]["p99_9_levels"])
        assert st["fraction_within_tolerance"] >= 0.999


def test_polar_method_error_is_large_where_frames_differ(measured):
    """The bounds are not vacuous: polar is off by far more than rounding on twisted frames."""
    for scene_name in ("sphere-pole", "torus", "mirrored"):
        assert measured(scene_name, "polar")["method"]["all"]["p99_9_levels"] > 50
    for scene_name in ("sphere-equator", "plane"):  # frames coincide: polar equals tbn there
        assert measured(scene_name, "polar")["method"]["all"]["p99_9_levels"] < TOLERANCE * 255


@pytest.mark.parametrize("scene_name,method", regress.GOLDEN_CASES)
def test_golden_frames(renderer, scene_name, method, request):
    regress.assert_golden(regress.golden_render(renderer, scene_name, method), regress.golden_path(scene_name, method))


@pytest.mark.parametrize("scene_name", regress.SCENES)
def test_world_space_methods_equal_tbn(measured, scene_name):
    """tbn-world is tbn with the map's normal taken out instead of L and H in, and polar-world
    the twisted polar frame used the same way: both shade like tbn."""
    for method in ("tbn-world", "polar-world", "polar-world-lean"):
        m = measured(scene_name, method)
        # float32 against float64 on the same pixels: half a level at p99.9 is float32 shading
        # rounding with a specular exponent, far below any frame difference (tens of levels)
        assert m["implementation"]["all"]["p99_9_levels"] <= 0.5
        # the bar the benchmark sets for "within the reference": one 8-bit level at p99
        assert m["method"]["all"]["p99_levels"] <= 1.0, (method, m["method"]["all"])
    # tbn-world's frame is tbn's and orthonormal: only float32 rounding separates them
    assert measured(scene_name, "tbn-world")["method"]["all"]["p99_9_levels"] <= 0.1


def test_tbn_vertex_error_is_the_interpolated_halfway_vector(measured):
    """tbn-vertex matches its own per-vertex mirror, and stays within a level of tbn on these
    small frames, the eye-facing pole of sphere-pole included: with MikkTSpace tangents each pole
    corner keeps its own cell's frame. (With the pole vertices welded across whole UV tiles, as
    tangents.py did before issue 18, their frames cancelled and p99.9 there was 37 levels.)"""
    m = measured("sphere-pole", "tbn-vertex")
    assert m["implementation"]["all"]["p99_9_levels"] <= 0.5  # float32 rounding, as above
    assert m["method"]["all"]["p99_9_levels"] < 1.0  # measured 0.14 (160x120)
    assert measured("plane", "tbn-vertex")["method"]["all"]["p99_9_levels"] < 1.0  # flat: H barely turns


def test_polar_world_buffer_is_smaller_than_tbn_world():
    assert bytes_per_vertex(METHODS["tbn-world"]) == 48  # position 12 + normal 12 + uv 8 + tangent 16
    assert bytes_per_vertex(METHODS["polar-world"]) == 40  # + two floats: the twist, w in its length
    assert bytes_per_vertex(METHODS["polar-world-lean"]) == 40  # the same vertex data


def test_polar_world_passes_the_validation_islands(renderer):
    """The validation scene's 8 turned and mirrored UV islands shade like the real hemisphere."""
    figs = validation.measure(renderer, [METHODS["polar-world"], METHODS["tbn-world"], METHODS["polar-world-lean"]])
    assert len(figs) == 24 and all(f.passed for f in figs), [(f.method, f.variant, f.quad_max) for f in figs]
