"""The map-kind warnings' measured error rates on the generated set (scripts/measure_map_kinds.py:
the project's own maps, built-in and committed, 16-bit and green-down bakes, grey height maps and
photo-like images). docs/conventions.md gives the rates, third-party maps and photographs included."""

import numpy as np
import pytest

from polarbump_gl.formats.maps.kind import COLOUR_SHARE, NORMAL_SHARE, colour_share, normal_share
from scripts.measure_map_kinds import generated, rates, verdicts


@pytest.fixture(scope="module")
def maps():
    return generated()


def test_no_false_positive_and_every_wrong_map_detected_on_the_generated_set(maps):
    got = rates(verdicts(maps))
    assert got == {
        "normal map as --normal-map (false positive)": (0, 30),
        "grey height map as --height-map (false positive)": (0, 14),
        "photograph as --normal-map (detected)": (24, 24),
        "normal map as --height-map (detected)": (30, 30),
    }


def test_the_thresholds_have_margin_both_ways(maps):
    # measured: normal maps 0.996..1.000 of unit outward texels, photo-like images at most 0.70;
    # grey maps 0 coloured texels, normal maps 0.998 or more
    normal = [normal_share(t) for t in maps["normal"].values()]
    photo = [normal_share(t) for t in maps["photo"].values()]
    assert min(normal) > NORMAL_SHARE + 0.05 and max(photo) < NORMAL_SHARE - 0.1
    assert max(colour_share(t) for t in maps["height"].values()) == 0.0 < COLOUR_SHARE
    assert min(colour_share(t) for t in maps["normal"].values()) > 0.9


def test_a_flat_normal_map_is_a_normal_map_and_mid_grey_is_not():
    flat = np.tile(np.array([128, 128, 255]) / 255, (8, 8, 1))
    grey = np.full((8, 8, 3), 128 / 255)
    assert normal_share(flat) == 1.0 and colour_share(flat) == 1.0
    assert normal_share(grey) == 0.0 and colour_share(grey) == 0.0
