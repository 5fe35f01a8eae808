import struct
import zlib

import numpy as np
import pytest
from PIL import Image

from polarbump_gl.errors import InputError
from polarbump_gl.formats.maps import height
from polarbump_gl.formats.maps.height import encode_normal_map, height_to_normal, load_height, save_normal_map
from polarbump_gl.formats.maps.png16 import read_png16

H, W, A, S = 32, 64, 0.5, 3.0
KX, KY = 2 * np.pi / W, 2 * np.pi / H
ROW, COL = np.mgrid[0:H, 0:W].astype(float)


def wave():
    """h = A sin(kx c) sin(ky r), plus its analytic gradient (per texel, y towards top)."""
    h = A * np.sin(KX * COL) * np.sin(KY * ROW)
    dx = A * KX * np.cos(KX * COL) * np.sin(KY * ROW)
    dy = -A * KY * np.sin(KX * COL) * np.cos(KY * ROW)  # up = decreasing row
    return h, dx, dy


def normal_from(dx, dy, s=S):
    n = np.stack([-s * dx, -s * dy, np.ones_like(dx)], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def test_matches_analytic_gradient():
    h, dx, dy = wave()
    n = height_to_normal(h, S)
    # Central differences of sin(k c) give exactly sin(k)/k times the derivative, so the
    # gradient error is |g| * (1 - sin(k)/k) <= |g| k^2 / 6.  normalize(-g, 1) is 1-Lipschitz
    # in g, so each component differs by at most S * max|g| * k^2 / 6 (10% margin for rounding).
    tol = 1.1 * S * max(np.abs(dx).max() * KX**2, np.abs(dy).max() * KY**2) / 6
    assert np.abs(n - normal_from(dx, dy)).max() <= tol
    # With the known sin(k)/k factor the match is exact up to float64 rounding (~1e-15).
    exact = normal_from(dx * np.sin(KX) / KX, dy * np.sin(KY) / KY)
    # The result is float32: rounding each component (|c| <= 1) to it errs by at most 2^-25, so
    # 2^-24 covers that and the float64 arithmetic before it (~1e-15).
    assert n.dtype == np.float32
    np.testing.assert_allclose(n, exact, rtol=0, atol=2**-24)
    # |n| of float32 components: sqrt(3) * 2^-25 at most, 1e-7 with a margin for the float32 sum
    np.testing.assert_allclose(np.linalg.norm(n.astype(np.float64), axis=-1), 1, atol=1e-7)


def test_orientation():
    # Height rising to the right and towards the image top: normal leans left and down.
    h = COL / W - ROW / H
    n = height_to_normal(h)
    assert (n[1:-1, 1:-1, 0] < 0).all() and (n[1:-1, 1:-1, 1] < 0).all()


def test_y_up_flips_only_y():
    h, _, _ = wave()
    gl, dx = height_to_normal(h, S, y_up=True), height_to_normal(h, S, y_up=False)
    np.testing.assert_array_equal(dx[..., 1], -gl[..., 1])
    np.testing.assert_array_equal(dx[..., [0, 2]], gl[..., [0, 2]])


def test_wraps_around_borders():
    h = np.zeros((8, 8))
    h[:, 0] = 1.0
    n = height_to_normal(h)
    assert (n[:, -1, 0] < 0).all() and (n[:, 1, 0] > 0).all()  # neighbours across the seam
    # Shifting the height shifts the normals exactly (no special border case).
    h, _, _ = wave()
    np.testing.assert_array_equal(
        height_to_normal(np.roll(h, (5, 9), (0, 1)), S), np.roll(height_to_normal(h, S), (5, 9), (0, 1))
    )


def test_bad_height_input():
    with pytest.raises(InputError, match="2-D"):
        height_to_normal(np.zeros(5))
    with pytest.raises(InputError, match="NaN"):
        height_to_normal(np.full((2, 2), np.nan))


def test_16bit_round_trip_exact(tmp_path):
    h, _, _ = wave()
    n = height_to_normal(h, S)
    p = tmp_path / "n16.png"
    save_normal_map(n, p, bits=16)
    q = read_png16(p)
    expected = np.rint((n.astype(np.float64) + 1) / 2 * 65535).astype(np.uint16)  # the writer's float64
    assert q.dtype == np.uint16 and q.shape == (H, W, 3)
    np.testing.assert_array_equal(q, expected)
    # Decoding back loses at most half a step of 2/65535.
    assert np.abs(q / 65535 * 2 - 1 - n).max() <= 1 / 65535 + 1e-12
    # Documented Pillow behaviour: 16-bit RGB opens as 8-bit "RGB" holding the high bytes.
    with Image.open(p) as im:
        assert im.mode == "RGB"
        np.testing.assert_array_equal(np.asarray(im), expected >> 8)


def test_8bit_encode(tmp_path):
    n = height_to_normal(wave()[0], S)
    im = encode_normal_map(n)
    assert im.mode == "RGB" and im.size == (W, H)
    np.testing.assert_array_equal(np.asarray(im), np.rint((n.astype(np.float64) + 1) / 2 * 255).astype(np.uint8))
    save_normal_map(n, tmp_path / "n8.png", bits=8)
    np.testing.assert_array_equal(np.asarray(Image.open(tmp_path / "n8.png")), np.asarray(im))
    with pytest.raises(InputError, match="save_normal_map"):
        encode_normal_map(n, bits=16)


def _filtered_png16(samples, filters):
    """Independent PNG encoder using the given filter type per row."""
    h, w, c = samples.shape
    raw = samples.astype(">u2").view(np.uint8).reshape(h, w * c * 2).astype(int)
    bpp, out, prev = 2 * c, bytearray(), np.zeros(raw.shape[1], int)
    for r, f in enumerate(filters):
        x = raw[r]
        a = np.concatenate([np.zeros(bpp, int), x[:-bpp]])
        cc = np.concatenate([np.zeros(bpp, int), prev[:-bpp]])
        if f == 0:
            pred = 0 * x
        elif f == 1:
            pred = a
        elif f == 2:
            pred = prev
        elif f == 3:
            pred = (a + prev) // 2
        else:
            p = a + prev - cc
            pa, pb, pc = abs(p - a), abs(p - prev), abs(p - cc)
            pred = np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, prev, cc))
        out += bytes([f]) + bytes(((x - pred) % 256).astype(np.uint8))
        prev = x

    def chunk(k, d):
        return struct.pack(">I", len(d)) + k + d + struct.pack(">I", zlib.crc32(k + d))

    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, {3: 2, 4: 6}[c], 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(bytes(out)))
        + chunk(b"IEND", b"")
    )


@pytest.mark.parametrize("channels", [3, 4])
def test_read_png16_all_filters(tmp_path, channels):
    data = np.random.default_rng(2).integers(0, 65536, (10, 7, channels)).astype(np.uint16)
    p = tmp_path / "f.png"
    p.write_bytes(_filtered_png16(data, [0, 1, 2, 3, 4, 4, 3, 2, 1, 0]))
    np.testing.assert_array_equal(read_png16(p), data)
    with Image.open(p) as im:  # Pillow's own unfiltering agrees on the high bytes
        np.testing.assert_array_equal(np.asarray(im), data >> 8)


def test_load_height_modes(tmp_path):
    g8 = np.arange(12, dtype=np.uint8).reshape(3, 4) * 20
    Image.fromarray(g8, "L").save(tmp_path / "l.png")
    np.testing.assert_allclose(load_height(tmp_path / "l.png"), g8 / 255, atol=1e-15)  # one division

    g16 = np.arange(12, dtype=np.uint16).reshape(3, 4) * 5000 + 7
    Image.fromarray(g16).save(tmp_path / "i16.png")
    np.testing.assert_allclose(load_height(tmp_path / "i16.png"), g16 / 65535, atol=1e-15)

    rgba = np.dstack([g8, g8 // 2, np.full_like(g8, 30), np.full_like(g8, 9)])
    Image.fromarray(rgba, "RGBA").save(tmp_path / "rgba.png")
    mean = (g8.astype(float) + g8 // 2 + 30) / 3 / 255  # alpha ignored
    np.testing.assert_allclose(load_height(tmp_path / "rgba.png"), mean, atol=1e-12)  # sum rounding

    rgb16 = np.dstack([g16, g16, g16 // 3])
    p = tmp_path / "rgb16.png"
    p.write_bytes(_filtered_png16(rgb16, [4, 1, 3]))
    # Full 16-bit precision, not Pillow's high byte; tolerance is float64 rounding only.
    np.testing.assert_allclose(load_height(p), rgb16.astype(float).mean(axis=2) / 65535, atol=1e-12)


def test_load_height_errors(tmp_path):
    with pytest.raises(InputError, match="not found") as info:
        load_height(tmp_path / "missing.png")
    assert "missing.png" in str(info.value)
    (tmp_path / "bad.png").write_bytes(b"definitely not an image")
    with pytest.raises(InputError, match="cannot decode"):
        load_height(tmp_path / "bad.png")


def _whole_image_float64(h, strength, y_up=True):
    """height_to_normal as it was before issue 20: whole-image float64 (kept here as the reference)."""
    dx = (np.roll(h, -1, axis=1) - np.roll(h, 1, axis=1)) / 2.0
    dy = (np.roll(h, 1, axis=0) - np.roll(h, -1, axis=0)) / 2.0
    n = np.stack([-strength * dx, -strength * dy, np.ones_like(h)], axis=-1)
    n /= np.abs(n).max(axis=-1, keepdims=True)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    if not y_up:
        n[..., 1] *= -1.0
    return n


@pytest.mark.parametrize("band_texels", [1, 64, 100, 1 << 18])  # one row, several, a ragged last band, one band
@pytest.mark.parametrize("strength, y_up", [(S, True), (10.0, False), (1e12, True)])
def test_bands_equal_the_whole_image_float64(monkeypatch, band_texels, strength, y_up):
    """The banded float32 form against the old whole-image float64 one: each band runs the same
    float64 operations on the same rows, so the only difference is the final rounding to float32,
    at most 2^-25 for components <= 1 (2^-24 allows a last-bit difference of the float64 steps)."""
    monkeypatch.setattr(height, "_BAND_TEXELS", band_texels)
    rng = np.random.default_rng(7)
    for h in (wave()[0], rng.random((37, 23)), rng.random((1, 5)), np.zeros((3, 1))):
        new, old = height_to_normal(h, strength, y_up), _whole_image_float64(h, strength, y_up)
        assert new.dtype == np.float32 and new.shape == old.shape
        np.testing.assert_allclose(new, old, rtol=0, atol=2**-24)
