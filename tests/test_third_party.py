"""The third-party assets (assets/third_party/*/SOURCE.md): each one's golden GL frame, and every
method's error on it against tbn, held to the figures committed in
tests/goldens/third_party_errors.json (`python -m tests.make_goldens --third-party`)."""

import pytest

from polarbump_gl.methods.registry import METHODS

from . import regress, third_party

pytestmark = pytest.mark.gl

ERRORS = third_party.load_errors()


def _recorded(name, method):
    try:
        return ERRORS[name][method]
    except KeyError:
        pytest.fail(f"no committed errors for {name}/{method}: run python -m tests.make_goldens --third-party")


@pytest.fixture(scope="module")
def measured(renderer):
    return {name: third_party.measure(renderer, name) for name in third_party.ASSETS}


@pytest.mark.parametrize("name", list(third_party.ASSETS))
def test_golden_frame(renderer, name):
    regress.assert_golden(
        third_party.golden_render(renderer, name),
        third_party.golden_path(name),
        "python -m tests.make_goldens --third-party",
    )


@pytest.mark.parametrize("name", list(third_party.ASSETS))
@pytest.mark.parametrize("method", list(METHODS))
def test_method_errors_against_tbn(measured, name, method):
    got, rec = measured[name][method], _recorded(name, method)
    # GL against its own float64 mirror: the project's 2/255 on 99.9 % of pixels, except the
    # nearest-entry sine tables (0.5 %, as tests/test_reference.py explains)
    need = 0.995 if method.endswith("-nearest") else 0.999
    assert got["implementation"]["fraction_within_tolerance"] >= need, got
    assert got["method"]["p99_levels"] <= regress.allowed(rec["method"]["p99_levels"]), (got, rec)
    assert got["method"]["mean_levels"] <= regress.allowed(rec["method"]["mean_levels"]), (got, rec)


def test_the_recorded_errors_tell_methods_apart():
    """The bounds are not vacuous: on the Barrel's baked normal map tbn is its own reference
    (p99 under a level) while polar, which ignores the file's frames, is tens of levels off."""
    assert ERRORS["Barrel"]["tbn"]["method"]["p99_levels"] < 1.0
    assert ERRORS["Barrel"]["tbn-world"]["method"]["p99_levels"] < 1.0
    assert ERRORS["Barrel"]["polar"]["method"]["p99_levels"] > 50.0
