"""8-bit normal maps decoded once per distinct texel (formats/maps/decode.decode_normal_map of uint8
texels): the normals it gives for the float texels / 255, bit for bit, on every path."""

import numpy as np
import pytest

from polarbump_gl.errors import InputError
from polarbump_gl.formats.maps import decode


def _map(h=64, w=48, levels=40) -> np.ndarray:
    rng = np.random.default_rng(11)
    t = rng.integers(0, levels, (h, w, 3)) * (255 // levels)  # few distinct texels, as on real maps
    t[0, :5] = 128  # mid-grey: not a normal
    t[1, :3] = (128, 128, 255)  # flat
    return t.astype(np.uint8)


@pytest.mark.parametrize("scale,y_up", [(1.0, True), (0.0, False), (2.5, True)])
def test_distinct_texel_decode_is_the_band_decode_bit_for_bit(monkeypatch, scale, y_up):
    t = _map()
    expected = decode.decode_normal_map(t / 255.0, "t", scale, y_up)
    monkeypatch.setattr(decode, "DISTINCT_MIN_TEXELS", 1)  # the distinct path even for a small map
    monkeypatch.setattr(decode, "_DECODE_TEXELS", 96)  # gathered in bands of 2 rows, on every core
    got = decode.decode_normal_map(t, "t", scale, y_up)
    assert got.dtype == np.float32 and np.array_equal(got, expected)


def test_a_map_without_repeats_and_a_grey_one_take_the_band_path(monkeypatch):
    monkeypatch.setattr(decode, "DISTINCT_MIN_TEXELS", 1)
    t = np.random.default_rng(2).integers(0, 256, (40, 40, 3)).astype(np.uint8)  # ~every texel distinct
    assert np.array_equal(decode.decode_normal_map(t, "t"), decode.decode_normal_map(t / 255.0, "t"))
    with pytest.raises(InputError, match="a normal map needs RGB channels, this image has 1"):
        decode.decode_normal_map(t[:, :, :1], "g.png")
